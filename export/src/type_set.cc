#include "export/type_set.h"

#include <algorithm>
#include <sstream>

namespace hilrig::exporter {

void TypeSet::Add(const TypeSource& source) {
  std::vector<LcmStruct> parsed = ParseLcm(source.text, source.origin);
  for (const LcmStruct& s : parsed) {
    if (const LcmStruct* prior = Find(s.full_name())) {
      throw LcmParseError(
          source.origin, s.line,
          "duplicate type " + s.full_name() + " (already declared in " + prior->origin + ")");
    }
  }
  for (LcmStruct& s : parsed) {
    storage_.push_back(std::move(s));
    const LcmStruct* p = &storage_.back();
    order_.push_back(p);
    by_name_.emplace(p->full_name(), p);
  }
}

const LcmStruct* TypeSet::Find(std::string_view full_name) const {
  const auto it = by_name_.find(full_name);
  return it == by_name_.end() ? nullptr : it->second;
}

std::uint64_t TypeSet::Fingerprint(const LcmStruct& s) const {
  std::vector<const LcmStruct*> path;
  return FingerprintOf(s, path);
}

std::uint64_t TypeSet::FingerprintOf(const LcmStruct& s,
                                     std::vector<const LcmStruct*>& path) const {
  // lcm-gen's C++ _computeHash(): a type already being hashed further out counts 0.
  if (std::find(path.begin(), path.end(), &s) != path.end()) return 0;
  path.push_back(&s);
  std::uint64_t hash = BaseHash(s);
  for (const LcmMember& m : s.members) {
    if (m.primitive) continue;
    const LcmStruct* nested = Find(m.type_name);
    if (nested == nullptr) {
      throw std::runtime_error(s.origin + ": " + s.full_name() + "." + m.name + ": type " +
                               m.type_name + " is not among the known types");
    }
    hash += FingerprintOf(*nested, path);
  }
  path.pop_back();
  return (hash << 1) + ((hash >> 63) & 1);
}

std::map<std::uint64_t, const LcmStruct*> TypeSet::ByFingerprint(
    std::vector<std::string>* problems) const {
  std::map<std::uint64_t, const LcmStruct*> out;
  for (const LcmStruct* s : order_) {
    try {
      const std::uint64_t fp = Fingerprint(*s);
      const auto [it, inserted] = out.emplace(fp, s);
      if (!inserted && problems != nullptr) {
        std::ostringstream msg;
        msg << s->full_name() << " (" << s->origin << ") has the same fingerprint as "
            << it->second->full_name() << " (" << it->second->origin << "); the first is used";
        problems->push_back(msg.str());
      }
    } catch (const std::runtime_error& e) {
      if (problems != nullptr) problems->push_back(e.what());
    }
  }
  return out;
}

}  // namespace hilrig::exporter
