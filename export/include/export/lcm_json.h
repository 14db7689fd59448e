#pragma once
// LCM messages as JSON, decoded from their bytes by a type's reflection (no generated code),
// and the JSON Schema of each type, for MCAP's "json" message encoding and "jsonschema" schema
// encoding (what Foxglove reads).

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include "export/type_set.h"

namespace hilrig::exporter {

/// A message that does not decode as its type. what() names the type and the field, e.g.
/// "hilrig.frame_stats_t.input_names[2]: truncated: 4 bytes needed at offset 120, the message
/// has 122".
class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Decodes messages of one type; the fingerprint is computed once.
class MessageDecoder {
 public:
  /// @throws std::runtime_error when a nested type of `type` is not in `types`.
  MessageDecoder(const TypeSet& types, const LcmStruct& type);
  const LcmStruct& type() const { return type_; }
  std::uint64_t fingerprint() const { return fingerprint_; }
  /// As DecodeToJson below.
  std::string Decode(std::span<const std::uint8_t> data, std::size_t* consumed = nullptr) const;

 private:
  const TypeSet& types_;
  const LcmStruct& type_;
  std::uint64_t fingerprint_;
};

/// Decodes one LCM message as `type` (`types` resolves its nested types) to compact JSON text:
/// an object with one key per member in declaration order. The wire format is LCM's: the
/// 8-byte big-endian fingerprint, then the members big-endian; strings as an int32 length that
/// counts the terminating NUL, the bytes, the NUL; booleans one byte (non-zero is true); byte
/// arrays raw; nested structs without their fingerprint. JSON has no NaN or infinity: such
/// doubles and floats are written as null. int64 values are written exactly (JavaScript
/// readers round those beyond 2^53). Bytes after the message are ignored, as LCM's decoders do.
/// @return the JSON text; `consumed` (if given) gets the bytes the message took.
/// @throws DecodeError on a fingerprint that is not the type's, a truncated message or a
/// negative variable array length.
std::string DecodeToJson(const TypeSet& types, const LcmStruct& type,
                         std::span<const std::uint8_t> data, std::size_t* consumed = nullptr);

/// The first 8 bytes of an LCM message, big-endian; nullopt when the message is shorter.
std::optional<std::uint64_t> ReadFingerprint(std::span<const std::uint8_t> data);

/// The JSON Schema (draft 2020-12) of `type`: "type": "object", one property per member
/// ("integer" with the primitive's range, "number", "string", "boolean", "array" with
/// minItems/maxItems for constant dimensions, nested structs inline), all of them required;
/// the .lcm comments as "description", the constants listed in the type's description.
/// @throws std::runtime_error when a nested type is not in `types`.
std::string MakeJsonSchema(const TypeSet& types, const LcmStruct& type);

}  // namespace hilrig::exporter
