#include "export/lcm_json.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <sstream>
#include <utility>
#include <vector>

#include "export/json_text.h"

namespace hilrig::exporter {
namespace {

std::string Hex(std::uint64_t v) {
  std::ostringstream s;
  s << "0x" << std::hex << v;
  return s.str();
}

// Smallest encoded size of one element of `m` (ignoring its dimensions), so that a length read
// from a corrupt message is refused before a long loop.
std::size_t MinElementSize(const TypeSet& types, const LcmMember& m, int depth = 0);

std::size_t MinStructSize(const TypeSet& types, const LcmStruct& s, int depth) {
  if (depth > 16) return 0;  // recursive types: stop counting, the decoder still checks
  std::size_t total = 0;
  for (const LcmMember& m : s.members) {
    std::size_t count = 1;
    for (const LcmDimension& d : m.dims) count = d.variable ? 0 : count * d.fixed;
    total += count * MinElementSize(types, m, depth + 1);
  }
  return total;
}

std::size_t MinElementSize(const TypeSet& types, const LcmMember& m, int depth) {
  if (!m.primitive) {
    const LcmStruct* nested = types.Find(m.type_name);
    return nested == nullptr ? 0 : MinStructSize(types, *nested, depth);
  }
  switch (*m.primitive) {
    case Primitive::kInt8:
    case Primitive::kByte:
    case Primitive::kBoolean:
      return 1;
    case Primitive::kInt16:
      return 2;
    case Primitive::kInt32:
    case Primitive::kFloat:
    case Primitive::kString:
      return 4;
    case Primitive::kInt64:
    case Primitive::kDouble:
      return 8;
  }
  return 1;
}

class Decoder {
 public:
  Decoder(const TypeSet& types, std::span<const std::uint8_t> data, std::string path)
      : types_(types), data_(data), path_(std::move(path)) {}

  void Struct(const LcmStruct& s, std::string& out) {
    // Integer scalars read so far: the variable dimensions refer to them.
    std::vector<std::pair<const std::string*, std::int64_t>> lengths;
    out += '{';
    bool first = true;
    for (const LcmMember& m : s.members) {
      if (!first) out += ',';
      first = false;
      AppendJsonString(out, m.name);
      out += ':';
      const std::size_t mark = path_.size();
      path_ += '.';
      path_ += m.name;
      if (m.dims.empty()) {
        const std::int64_t v = Element(m, out);
        if (m.primitive && IsInteger(*m.primitive)) lengths.emplace_back(&m.name, v);
      } else {
        std::vector<std::int64_t> sizes;
        for (const LcmDimension& d : m.dims) {
          std::int64_t n = d.fixed;
          if (d.variable) {
            const auto it = std::find_if(lengths.begin(), lengths.end(),
                                         [&](const auto& e) { return *e.first == d.size; });
            // ParseLcm guarantees an earlier integer scalar of that name.
            n = it == lengths.end() ? 0 : it->second;
            if (n < 0) {
              throw DecodeError(path_ + ": length " + d.size + " = " + std::to_string(n) +
                                " is negative");
            }
          }
          sizes.push_back(n);
        }
        Array(m, sizes, 0, out);
      }
      path_.resize(mark);
    }
    out += '}';
  }

  std::size_t position() const { return pos_; }

 private:
  void Array(const LcmMember& m, const std::vector<std::int64_t>& sizes, std::size_t level,
             std::string& out) {
    const auto count = static_cast<std::uint64_t>(sizes[level]);
    // Each element of this level takes at least `per` bytes: a length read from a corrupt
    // message is refused here rather than looped over.
    std::uint64_t per = std::min<std::uint64_t>(MinElementSize(types_, m), data_.size() + 1);
    for (std::size_t k = level + 1; k < sizes.size() && per > 0; ++k) {
      const auto inner = static_cast<std::uint64_t>(sizes[k]);
      // Both factors are at most the message size + 1 (< 2^31): no overflow.
      per = inner > data_.size() ? data_.size() + 1
                                 : std::min<std::uint64_t>(per * inner, data_.size() + 1);
    }
    if (per > 0 && count > (data_.size() - pos_) / per) {
      throw DecodeError(path_ + ": truncated: " + std::to_string(count) + " elements of at least " +
                        std::to_string(per) + " bytes needed at offset " + std::to_string(pos_) +
                        ", the message has " + std::to_string(data_.size()));
    }
    if (per == 0 && count > data_.size()) {
      throw DecodeError(path_ + ": " + std::to_string(count) +
                        " empty elements, more than the message has bytes (" +
                        std::to_string(data_.size()) + ")");
    }
    out += '[';
    for (std::uint64_t k = 0; k < count; ++k) {
      if (k > 0) out += ',';
      const std::size_t mark = path_.size();
      path_ += '[';
      path_ += std::to_string(k);
      path_ += ']';
      if (level + 1 == sizes.size()) {
        Element(m, out);
      } else {
        Array(m, sizes, level + 1, out);
      }
      path_.resize(mark);
    }
    out += ']';
  }

  // One value of the member's type; returns it when it is an integer (for lengths).
  std::int64_t Element(const LcmMember& m, std::string& out) {
    if (!m.primitive) {
      const LcmStruct* nested = types_.Find(m.type_name);
      if (nested == nullptr) throw DecodeError(path_ + ": unknown type " + m.type_name);
      Struct(*nested, out);
      return 0;
    }
    switch (*m.primitive) {
      case Primitive::kInt8: {
        const auto v = static_cast<std::int8_t>(Read(1));
        out += std::to_string(v);
        return v;
      }
      case Primitive::kInt16: {
        const auto v = static_cast<std::int16_t>(Read(2));
        out += std::to_string(v);
        return v;
      }
      case Primitive::kInt32: {
        const auto v = static_cast<std::int32_t>(Read(4));
        out += std::to_string(v);
        return v;
      }
      case Primitive::kInt64: {
        const auto v = static_cast<std::int64_t>(Read(8));
        out += std::to_string(v);
        return v;
      }
      case Primitive::kByte:
        out += std::to_string(Read(1));
        return 0;
      case Primitive::kBoolean:
        out += Read(1) != 0 ? "true" : "false";
        return 0;
      case Primitive::kFloat:
        AppendJsonNumber(out, std::bit_cast<float>(static_cast<std::uint32_t>(Read(4))));
        return 0;
      case Primitive::kDouble:
        AppendJsonNumber(out, std::bit_cast<double>(Read(8)));
        return 0;
      case Primitive::kString: {
        const auto length = static_cast<std::int32_t>(Read(4));  // with the NUL
        if (length < 1) {
          throw DecodeError(path_ + ": string length " + std::to_string(length) + " at offset " +
                            std::to_string(pos_ - 4) +
                            " (it counts the terminating NUL, so it is at least 1)");
        }
        Need(static_cast<std::size_t>(length));
        const auto* chars = reinterpret_cast<const char*>(data_.data() + pos_);
        AppendJsonString(out, std::string_view(chars, static_cast<std::size_t>(length) - 1));
        pos_ += static_cast<std::size_t>(length);
        return 0;
      }
    }
    return 0;
  }

  void Need(std::size_t n) const {
    if (n > data_.size() - pos_) {
      throw DecodeError(path_ + ": truncated: " + std::to_string(n) + " bytes needed at offset " +
                        std::to_string(pos_) + ", the message has " + std::to_string(data_.size()));
    }
  }

  // n bytes big-endian.
  std::uint64_t Read(std::size_t n) {
    Need(n);
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v = (v << 8) | data_[pos_ + i];
    pos_ += n;
    return v;
  }

  const TypeSet& types_;
  std::span<const std::uint8_t> data_;
  std::size_t pos_ = 8;  // after the fingerprint
  std::string path_;     // "hilrig.x_t.member[3]": where an error happened
};

// ---------------------------------------------------------------------------------------------
// JSON Schema

// Puts "description" first into the object text `schema` ("{...}").
std::string WithDescription(const std::string& schema, const std::string& description) {
  if (description.empty()) return schema;
  std::string out = "{\"description\":";
  AppendJsonString(out, description);
  if (schema != "{}") out += ',';
  out.append(schema, 1, std::string::npos);
  return out;
}

std::string PrimitiveSchema(Primitive p) {
  switch (p) {
    case Primitive::kInt8:
      return R"({"type":"integer","minimum":-128,"maximum":127})";
    case Primitive::kInt16:
      return R"({"type":"integer","minimum":-32768,"maximum":32767})";
    case Primitive::kInt32:
      return R"({"type":"integer","minimum":-2147483648,"maximum":2147483647})";
    case Primitive::kInt64:
      return R"({"type":"integer"})";
    case Primitive::kByte:
      return R"({"type":"integer","minimum":0,"maximum":255})";
    case Primitive::kFloat:
    case Primitive::kDouble:
      return R"({"type":"number"})";
    case Primitive::kString:
      return R"({"type":"string"})";
    case Primitive::kBoolean:
      return R"({"type":"boolean"})";
  }
  return "{}";
}

class SchemaWriter {
 public:
  explicit SchemaWriter(const TypeSet& types) : types_(types) {}

  std::string Object(const LcmStruct& s, bool top) {
    if (std::find(path_.begin(), path_.end(), &s) != path_.end()) {
      std::string out = R"({"type":"object","description":)";
      AppendJsonString(out, s.full_name() + " (recursive: not expanded here)");
      return out + "}";
    }
    path_.push_back(&s);
    std::string out = "{";
    if (top) out += R"("$schema":"https://json-schema.org/draft/2020-12/schema",)";
    out += "\"title\":";
    AppendJsonString(out, s.full_name());
    const std::string description = StructDescription(s);
    if (!description.empty()) {
      out += ",\"description\":";
      AppendJsonString(out, description);
    }
    out += R"(,"type":"object","properties":{)";
    bool first = true;
    for (const LcmMember& m : s.members) {
      if (!first) out += ',';
      first = false;
      AppendJsonString(out, m.name);
      out += ':';
      out += Member(s, m);
    }
    out += R"(},"required":[)";
    first = true;
    for (const LcmMember& m : s.members) {
      if (!first) out += ',';
      first = false;
      AppendJsonString(out, m.name);
    }
    out += R"(],"additionalProperties":false})";
    path_.pop_back();
    return out;
  }

 private:
  static std::string StructDescription(const LcmStruct& s) {
    std::string d = s.comment;
    if (!s.constants.empty()) {
      d += d.empty() ? "Constants: " : "\nConstants: ";
      bool first = true;
      for (const LcmConstant& c : s.constants) {
        if (!first) d += ", ";
        first = false;
        d += c.name + " = " + c.value;
        if (!c.comment.empty()) d += " (" + c.comment + ")";
      }
      d += ".";
    }
    return d;
  }

  std::string Member(const LcmStruct& s, const LcmMember& m) {
    std::string item;
    if (m.primitive) {
      item = PrimitiveSchema(*m.primitive);
    } else {
      const LcmStruct* nested = types_.Find(m.type_name);
      if (nested == nullptr) {
        throw std::runtime_error(s.origin + ": " + s.full_name() + "." + m.name + ": type " +
                                 m.type_name + " is not among the known types");
      }
      item = Object(*nested, false);
    }
    std::string shape;
    for (auto d = m.dims.rbegin(); d != m.dims.rend(); ++d) {
      std::string a = R"({"type":"array","items":)" + item;
      if (!d->variable) {
        a += ",\"minItems\":" + d->size + ",\"maxItems\":" + d->size;
      }
      item = a + "}";
    }
    std::string description = m.comment;
    bool variable = false;
    for (const LcmDimension& d : m.dims) {
      shape += "[" + d.size + "]";
      variable = variable || d.variable;
    }
    if (variable) description += (description.empty() ? "" : " ") + ("(dimensions " + shape + ")");
    return WithDescription(item, description);
  }

  const TypeSet& types_;
  std::vector<const LcmStruct*> path_;
};

}  // namespace

MessageDecoder::MessageDecoder(const TypeSet& types, const LcmStruct& type)
    : types_(types), type_(type), fingerprint_(types.Fingerprint(type)) {}

std::string MessageDecoder::Decode(std::span<const std::uint8_t> data,
                                   std::size_t* consumed) const {
  const std::optional<std::uint64_t> fp = ReadFingerprint(data);
  if (!fp) {
    throw DecodeError(type_.full_name() + ": truncated: the message has " +
                      std::to_string(data.size()) + " bytes, fewer than its 8-byte fingerprint");
  }
  if (*fp != fingerprint_) {
    throw DecodeError(type_.full_name() + ": fingerprint " + Hex(*fp) + " is not the type's (" +
                      Hex(fingerprint_) + ")");
  }
  Decoder d(types_, data, type_.full_name());
  std::string out;
  out.reserve(data.size() * 2);
  d.Struct(type_, out);
  if (consumed != nullptr) *consumed = d.position();
  return out;
}

std::string DecodeToJson(const TypeSet& types, const LcmStruct& type,
                         std::span<const std::uint8_t> data, std::size_t* consumed) {
  return MessageDecoder(types, type).Decode(data, consumed);
}

std::optional<std::uint64_t> ReadFingerprint(std::span<const std::uint8_t> data) {
  if (data.size() < 8) return std::nullopt;
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < 8; ++i) v = (v << 8) | data[i];
  return v;
}

std::string MakeJsonSchema(const TypeSet& types, const LcmStruct& type) {
  return SchemaWriter(types).Object(type, true);
}

}  // namespace hilrig::exporter
