#pragma once
// LCM type reflection: the .lcm grammar as lcm-gen reads it (lcm-proj/lcm lcmgen/lcmgen.c),
// parsed into a plain model, and the type fingerprint lcm-gen computes from it.
//
// Understood: `package a.b;`, `struct NAME { ... }` (several per file), `const TYPE NAME = VALUE
// [, NAME = VALUE]*;`, members `TYPE NAME[dim]* [, NAME[dim]*]*;` with the primitive types
// int8_t int16_t int32_t int64_t byte float double string boolean or another struct by name
// (`other_t`, resolved in the file's package, or `pkg.other_t`), fixed (`[4]`) and variable
// (`[n]`, n an earlier integer member that is not an array) dimensions, `//` and `/* */`
// comments. LCM's deprecated `enum` is refused.
//
// Set-up code: everything here allocates and throws.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hilrig::exporter {

enum class Primitive : std::uint8_t {
  kInt8,
  kInt16,
  kInt32,
  kInt64,
  kByte,
  kFloat,
  kDouble,
  kString,
  kBoolean,
};

/// The LCM spelling ("int8_t", "boolean", ...).
const char* LcmName(Primitive p);
/// The primitive an LCM type name denotes, if it is one.
std::optional<Primitive> PrimitiveFromName(std::string_view name);
/// int8_t .. int64_t: the types LCM allows as variable array dimensions.
bool IsInteger(Primitive p);

/// One array dimension: `[4]` (constant) or `[n]` (the value of member n).
struct LcmDimension {
  bool variable = false;
  std::string size;        ///< as written: "4" or "n" (the fingerprint hashes this text)
  std::int64_t fixed = 0;  ///< the constant size (> 0); 0 for a variable dimension
};

/// A data member. Members declared together (`double a, b[2];`) become one each.
struct LcmMember {
  std::string name;
  /// The type as lcm-gen names it: a primitive ("double") or a struct's full name
  /// ("hilrig.other_t"; a name without a package gets the file's package).
  std::string type_name;
  std::optional<Primitive> primitive;  ///< empty for a nested struct
  std::vector<LcmDimension> dims;      ///< outermost first; empty for a scalar
  std::string comment;                 ///< the .lcm comment that documents it ("" if none)
  int line = 0;
};

/// A `const` declaration: not on the wire, not in the fingerprint.
struct LcmConstant {
  std::string type_name;
  std::string name;
  std::string value;  ///< as written
  std::string comment;
};

struct LcmStruct {
  std::string package;  ///< "hilrig" ("" when the file has no package)
  std::string name;     ///< "vehicle_state_t"
  std::string comment;  ///< the comment before `struct`
  std::vector<LcmConstant> constants;
  std::vector<LcmMember> members;
  std::string origin;  ///< where the source came from (a path, "log ..."), for messages
  int line = 0;

  /// "hilrig.vehicle_state_t" (the name alone without a package), as lcm-gen's TYPES.
  std::string full_name() const;
  const LcmMember* FindMember(std::string_view member) const;
};

/// A syntax or consistency error in .lcm text. what() reads `ORIGIN:LINE: message`.
class LcmParseError : public std::runtime_error {
 public:
  LcmParseError(const std::string& origin, int line, const std::string& message);
  int line() const { return line_; }

 private:
  int line_;
};

/// Parses one .lcm file's text. `origin` names it in errors and in LcmStruct::origin.
/// Comments: a member's comment is the comment block on the lines right above it (up to a blank
/// line; it also documents the members that follow it without a blank line, as a heading does)
/// and the comment after it on its own line, joined by a space.
/// @throws LcmParseError
std::vector<LcmStruct> ParseLcm(std::string_view text, const std::string& origin);

/// lcm-gen's lcm_struct_hash(): the member names, primitive type names and dimensions, hashed
/// from 0x12345678 (the struct's name and nested types' names are left out on purpose). The
/// fingerprint on the wire adds the nested types' fingerprints and rotates left by one; see
/// TypeSet::Fingerprint.
std::uint64_t BaseHash(const LcmStruct& s);

}  // namespace hilrig::exporter
