#pragma once
// A set of LCM types parsed from .lcm sources, with the fingerprints lcm-gen's generated code
// computes (getHash()): nested types resolved by full name within the set.

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "export/lcm_type.h"

namespace hilrig::exporter {

/// One .lcm source: its text and where it came from (a path, or "HILRIG_LOG_META ...").
struct TypeSource {
  std::string origin;
  std::string text;
};

class TypeSet {
 public:
  TypeSet() = default;
  // Structs are referred to by pointer (Find, FindByFingerprint): not copyable.
  TypeSet(const TypeSet&) = delete;
  TypeSet& operator=(const TypeSet&) = delete;
  TypeSet(TypeSet&&) = default;
  TypeSet& operator=(TypeSet&&) = default;

  /// Parses `source` and adds its structs.
  /// @throws LcmParseError, also when a struct's full name is already in the set.
  void Add(const TypeSource& source);

  const LcmStruct* Find(std::string_view full_name) const;
  const std::vector<const LcmStruct*>& structs() const { return order_; }

  /// What getHash() of the generated code returns: rotl1(BaseHash + the fingerprints of the
  /// nested members' types, one per member), a type already on the path from the outermost
  /// type counting 0 (lcm-gen's __lcm_hash_ptr recursion guard).
  /// @throws std::runtime_error naming the struct, member and type when a nested type is not
  /// in the set.
  std::uint64_t Fingerprint(const LcmStruct& s) const;

  /// Every struct whose fingerprint can be computed, by fingerprint; those with a missing
  /// nested type are left out and described in `problems` (when given).
  std::map<std::uint64_t, const LcmStruct*> ByFingerprint(
      std::vector<std::string>* problems = nullptr) const;

 private:
  std::uint64_t FingerprintOf(const LcmStruct& s, std::vector<const LcmStruct*>& path) const;

  std::deque<LcmStruct> storage_;  // push_back keeps references valid
  std::vector<const LcmStruct*> order_;
  std::map<std::string, const LcmStruct*, std::less<>> by_name_;
};

}  // namespace hilrig::exporter
