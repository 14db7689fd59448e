#include "export/lcm_type.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace hilrig::exporter {
namespace {

struct PrimitiveName {
  Primitive primitive;
  const char* name;
};
constexpr PrimitiveName kPrimitives[] = {
    {Primitive::kInt8, "int8_t"},     {Primitive::kInt16, "int16_t"},
    {Primitive::kInt32, "int32_t"},   {Primitive::kInt64, "int64_t"},
    {Primitive::kByte, "byte"},       {Primitive::kFloat, "float"},
    {Primitive::kDouble, "double"},   {Primitive::kString, "string"},
    {Primitive::kBoolean, "boolean"},
};

// ---------------------------------------------------------------------------------------------
// Tokens

struct Token {
  enum class Kind : std::uint8_t { kWord, kPunct, kComment, kEnd };
  Kind kind = Kind::kEnd;
  std::string text;  // a comment's text without its markers
  int line = 0;
  int end_line = 0;
  bool trailing = false;  // a comment after code on the same line
};

bool IsPunct(char c) {
  return c == '{' || c == '}' || c == '[' || c == ']' || c == ';' || c == ',' || c == '=';
}

std::string Trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

std::string TrimRight(std::string_view s) {
  std::size_t e = s.size();
  while (e > 0 && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(0, e));
}

// Joins the lines of a comment block into one description: wrapped lines become one line,
// an empty line or an indented line starts a new line (lists, diagrams).
std::string JoinCommentLines(const std::vector<std::string>& lines) {
  std::string out;
  bool paragraph = false;
  for (const std::string& raw : lines) {
    const std::string line = TrimRight(raw);
    if (Trim(line).empty()) {
      paragraph = !out.empty();
      continue;
    }
    const bool indented = !line.empty() && std::isspace(static_cast<unsigned char>(line[0]));
    if (out.empty()) {
      out = Trim(line);
    } else if (paragraph) {
      out += "\n" + Trim(line);
    } else if (indented) {
      out += "\n" + line;
    } else {
      out += " " + Trim(line);
    }
    paragraph = false;
  }
  return out;
}

// `// text`: the text after the slashes and one space.
std::string LineCommentText(std::string_view body) {
  std::size_t i = 0;
  while (i < body.size() && body[i] == '/') ++i;
  if (i < body.size() && body[i] == ' ') ++i;
  return TrimRight(body.substr(i));
}

// `/* ... */`: each line without its leading ` * `.
std::vector<std::string> BlockCommentLines(std::string_view body) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= body.size()) {
    std::size_t end = body.find('\n', start);
    if (end == std::string_view::npos) end = body.size();
    std::string_view l = body.substr(start, end - start);
    std::size_t i = 0;
    while (i < l.size() && (l[i] == ' ' || l[i] == '\t')) ++i;
    if (i < l.size() && l[i] == '*') {
      ++i;
      if (i < l.size() && l[i] == ' ') ++i;
      l = l.substr(i);
    } else {
      l = l.substr(i);
    }
    lines.push_back(TrimRight(l));
    start = end + 1;
  }
  while (!lines.empty() && Trim(lines.front()).empty()) lines.erase(lines.begin());
  while (!lines.empty() && Trim(lines.back()).empty()) lines.pop_back();
  return lines;
}

std::vector<Token> Tokenize(std::string_view text, const std::string& origin) {
  std::vector<Token> tokens;
  int line = 1;
  int last_code_line = 0;
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (i < n) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    Token t;
    t.line = line;
    if (c == '/' && i + 1 < n && text[i + 1] == '/') {
      std::size_t end = text.find('\n', i);
      if (end == std::string_view::npos) end = n;
      t.kind = Token::Kind::kComment;
      t.text = LineCommentText(text.substr(i, end - i));
      t.end_line = line;
      t.trailing = last_code_line == line;
      i = end;
    } else if (c == '/' && i + 1 < n && text[i + 1] == '*') {
      const std::size_t end = text.find("*/", i + 2);
      if (end == std::string_view::npos) {
        throw LcmParseError(origin, line, "unterminated /* comment");
      }
      const std::string_view body = text.substr(i + 2, end - i - 2);
      t.kind = Token::Kind::kComment;
      for (const std::string& l : BlockCommentLines(body)) {
        t.text += (t.text.empty() ? "" : "\n") + l;
      }
      t.trailing = last_code_line == line;
      for (char b : body) line += b == '\n' ? 1 : 0;
      t.end_line = line;
      i = end + 2;
    } else if (IsPunct(c)) {
      t.kind = Token::Kind::kPunct;
      t.text = std::string(1, c);
      t.end_line = line;
      last_code_line = line;
      ++i;
    } else {
      std::size_t end = i;
      while (end < n && !std::isspace(static_cast<unsigned char>(text[end])) &&
             !IsPunct(text[end]) &&
             !(text[end] == '/' && end + 1 < n && (text[end + 1] == '/' || text[end + 1] == '*'))) {
        ++end;
      }
      t.kind = Token::Kind::kWord;
      t.text = std::string(text.substr(i, end - i));
      t.end_line = line;
      last_code_line = line;
      i = end;
    }
    tokens.push_back(std::move(t));
  }
  Token end;
  end.kind = Token::Kind::kEnd;
  end.line = end.end_line = line;
  tokens.push_back(end);
  return tokens;
}

bool IsIdentifier(std::string_view s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

// `a.b.c`: identifiers joined by dots.
bool IsDottedName(std::string_view s) {
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = s.find('.', start);
    if (!IsIdentifier(s.substr(start, dot == std::string_view::npos ? dot : dot - start))) {
      return false;
    }
    if (dot == std::string_view::npos) return true;
    start = dot + 1;
  }
}

bool ParseInteger(const std::string& s, long long* v) {
  errno = 0;
  char* end = nullptr;
  *v = std::strtoll(s.c_str(), &end, 0);
  return end != s.c_str() && *end == '\0' && errno == 0;
}

bool ParseReal(const std::string& s, double* v) {
  errno = 0;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && errno == 0;
}

// ---------------------------------------------------------------------------------------------
// Parser

class Parser {
 public:
  Parser(std::string_view text, const std::string& origin)
      : origin_(origin), tokens_(Tokenize(text, origin)) {}

  std::vector<LcmStruct> ParseFile() {
    std::vector<LcmStruct> out;
    while (true) {
      const Token& t = NextCode();
      if (t.kind == Token::Kind::kEnd) break;
      if (t.kind == Token::Kind::kWord && t.text == "package") {
        const Token& name = ExpectWord("a package name");
        if (!IsDottedName(name.text)) Fail(name, "invalid package name '" + name.text + "'");
        package_ = name.text;
        Expect(";");
        group_.clear();
      } else if (t.kind == Token::Kind::kWord && t.text == "struct") {
        out.push_back(ParseStruct(t));
      } else if (t.kind == Token::Kind::kWord && t.text == "enum") {
        Fail(t, "enums are not supported (deprecated in LCM; use int8_t constants)");
      } else {
        Fail(t, "expected `package` or `struct` (got '" + t.text + "')");
      }
    }
    return out;
  }

 private:
  [[noreturn]] void Fail(const Token& t, const std::string& message) const {
    throw LcmParseError(origin_, t.line, message);
  }

  // The next token that is not a comment. Own-line comments on the way become the current
  // comment block (group_); a blank line before a token ends the block's reach.
  const Token& PeekCode() {
    while (tokens_[pos_].kind == Token::Kind::kComment) {
      const Token& c = tokens_[pos_];
      if (!c.trailing) {
        if (!group_.empty() && c.line == group_end_line_ + 1) {
          group_ += "\n" + c.text;
        } else {
          group_ = c.text;
        }
        group_end_line_ = c.end_line;
      }
      ++pos_;
    }
    const Token& t = tokens_[pos_];
    if (!group_.empty() && pos_ > 0 && t.line > tokens_[pos_ - 1].end_line + 1) group_.clear();
    return t;
  }

  const Token& NextCode() {
    const Token& t = PeekCode();
    if (t.kind != Token::Kind::kEnd) ++pos_;
    return t;
  }

  bool TryConsume(const char* punct) {
    const Token& t = PeekCode();
    if (t.kind == Token::Kind::kPunct && t.text == punct) {
      ++pos_;
      return true;
    }
    return false;
  }

  const Token& Expect(const char* punct) {
    const Token& t = NextCode();
    if (t.kind != Token::Kind::kPunct || t.text != punct) {
      Fail(t, std::string("expected `") + punct + "` (got " + Describe(t) + ")");
    }
    return t;
  }

  const Token& ExpectWord(const std::string& what) {
    const Token& t = NextCode();
    if (t.kind != Token::Kind::kWord) Fail(t, "expected " + what + " (got " + Describe(t) + ")");
    return t;
  }

  static std::string Describe(const Token& t) {
    return t.kind == Token::Kind::kEnd ? std::string("the end of the file") : "'" + t.text + "'";
  }

  // The comment after a statement on its last line, if any.
  std::string TrailingComment(int line) {
    const Token& t = tokens_[pos_];
    if (t.kind == Token::Kind::kComment && t.trailing && t.line == line) {
      ++pos_;
      return t.text;
    }
    return "";
  }

  // The comment block above and the comment after a statement, as one description.
  static std::string Describe(const std::string& group, const std::string& trailing) {
    std::string d = JoinCommentLines(SplitLines(group));
    const std::string t = JoinCommentLines(SplitLines(trailing));
    if (!t.empty()) d += (d.empty() ? "" : " ") + t;
    return d;
  }

  static std::vector<std::string> SplitLines(const std::string& text) {
    std::vector<std::string> lines;
    std::size_t start = 0;
    while (!text.empty() && start <= text.size()) {
      std::size_t end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      lines.push_back(text.substr(start, end - start));
      start = end + 1;
    }
    return lines;
  }

  LcmStruct ParseStruct(const Token& keyword) {
    LcmStruct s;
    s.package = package_;
    s.origin = origin_;
    s.comment = Describe(group_, "");
    group_.clear();
    const Token& name = ExpectWord("a struct name");
    if (!IsIdentifier(name.text)) Fail(name, "invalid struct name '" + name.text + "'");
    s.name = name.text;
    s.line = keyword.line;
    Expect("{");
    group_.clear();
    while (true) {
      const Token& t = PeekCode();
      if (t.kind == Token::Kind::kEnd) {
        Fail(t, "end of the file in struct " + s.name + ": expected `}`");
      }
      if (t.kind == Token::Kind::kPunct && t.text == "}") {
        ++pos_;
        break;
      }
      if (t.kind == Token::Kind::kWord && t.text == "const") {
        ++pos_;
        ParseConst(s);
      } else {
        ParseMember(s);
      }
    }
    group_.clear();
    return s;
  }

  void CheckNewName(const LcmStruct& s, const Token& name) const {
    if (!IsIdentifier(name.text)) {
      Fail(name, "invalid member name '" + name.text + "': must start with [a-zA-Z_]");
    }
    bool taken = s.FindMember(name.text) != nullptr;
    for (const LcmConstant& c : s.constants) taken = taken || c.name == name.text;
    if (taken) Fail(name, "duplicate member name '" + name.text + "' in " + s.name);
  }

  void ParseConst(LcmStruct& s) {
    const Token& type = ExpectWord("a constant type");
    const std::optional<Primitive> p = PrimitiveFromName(type.text);
    if (!p || *p == Primitive::kByte || *p == Primitive::kString || *p == Primitive::kBoolean) {
      Fail(type, "invalid type for const: '" + type.text +
                     "' (expected int8_t, int16_t, int32_t, int64_t, float or double)");
    }
    const std::size_t first = s.constants.size();
    while (true) {
      const Token& name = ExpectWord("a constant name");
      CheckNewName(s, name);
      Expect("=");
      const Token& value = ExpectWord("a constant value");
      CheckConstValue(*p, value);
      s.constants.push_back({type.text, name.text, value.text, ""});
      if (!TryConsume(",")) break;
    }
    const Token& semi = Expect(";");
    const std::string comment = Describe(group_, TrailingComment(semi.line));
    for (std::size_t i = first; i < s.constants.size(); ++i) s.constants[i].comment = comment;
  }

  void CheckConstValue(Primitive p, const Token& value) const {
    if (p == Primitive::kFloat || p == Primitive::kDouble) {
      double v = 0;
      if (!ParseReal(value.text, &v)) {
        Fail(value, "expected a floating point value (got '" + value.text + "')");
      }
      if (p == Primitive::kFloat && std::isfinite(v) &&
          std::fabs(v) > static_cast<double>(std::numeric_limits<float>::max())) {
        Fail(value, "value out of range for float: " + value.text);
      }
      return;
    }
    long long v = 0;
    if (!ParseInteger(value.text, &v)) {
      Fail(value, "expected an integer value (got '" + value.text + "')");
    }
    long long lo = std::numeric_limits<long long>::min(),
              hi = std::numeric_limits<long long>::max();
    if (p == Primitive::kInt8) lo = INT8_MIN, hi = INT8_MAX;
    if (p == Primitive::kInt16) lo = INT16_MIN, hi = INT16_MAX;
    if (p == Primitive::kInt32) lo = INT32_MIN, hi = INT32_MAX;
    if (v < lo || v > hi) {
      Fail(value, "value out of range for " + std::string(LcmName(p)) + ": " + value.text);
    }
  }

  void ParseMember(LcmStruct& s) {
    const Token& type = ExpectWord("a type");
    if (type.text == "struct" || type.text == "enum") {
      Fail(type, "nested declarations (" + type.text + " inside a struct) are not supported");
    }
    if (!IsDottedName(type.text)) Fail(type, "invalid type name '" + type.text + "'");
    const std::optional<Primitive> primitive = PrimitiveFromName(type.text);
    std::string type_name = type.text;
    if (!primitive && type_name.find('.') == std::string::npos && !package_.empty()) {
      type_name = package_ + "." + type_name;  // lcm-gen: the last `package` directive
    }
    const std::size_t first = s.members.size();
    while (true) {
      const Token& name = ExpectWord("a member name");
      CheckNewName(s, name);
      LcmMember m;
      m.name = name.text;
      m.type_name = type_name;
      m.primitive = primitive;
      m.line = name.line;
      while (TryConsume("[")) m.dims.push_back(ParseDimension(s));
      s.members.push_back(std::move(m));
      if (!TryConsume(",")) break;
    }
    const Token& semi = Expect(";");
    const std::string comment = Describe(group_, TrailingComment(semi.line));
    for (std::size_t i = first; i < s.members.size(); ++i) s.members[i].comment = comment;
  }

  LcmDimension ParseDimension(const LcmStruct& s) {
    const Token& size = NextCode();
    if (size.kind != Token::Kind::kWord) {
      Fail(size, "array sizes must be a constant or a member's name (got " + Describe(size) + ")");
    }
    LcmDimension d;
    d.size = size.text;
    if (std::isdigit(static_cast<unsigned char>(size.text[0]))) {
      long long v = 0;
      if (!ParseInteger(size.text, &v) || v <= 0 || v > INT32_MAX) {
        Fail(size, "constant array size must be an integer > 0 (got '" + size.text + "')");
      }
      d.fixed = v;
    } else {
      if (!IsIdentifier(size.text)) {
        Fail(size, "invalid array size variable name '" + size.text + "'");
      }
      const LcmMember* n = s.FindMember(size.text);
      if (n == nullptr) {
        Fail(size, "unknown variable array index '" + size.text +
                       "': index variables must be declared before the array");
      }
      if (!n->dims.empty()) {
        Fail(size, "array dimension '" + size.text + "' must not be an array");
      }
      if (!n->primitive || !IsInteger(*n->primitive)) {
        Fail(size, "array dimension '" + size.text + "' must be an integer type (int8_t .. " +
                       "int64_t; it is " + n->type_name + ")");
      }
      d.variable = true;
    }
    Expect("]");
    return d;
  }

  std::string origin_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  std::string package_;
  std::string group_;  // the own-line comment block before the current statement
  int group_end_line_ = 0;
};

// lcm-gen's hash_update(): ((v << 8) ^ (v >> 55)) + c on an int64_t (arithmetic shift), with
// the character as a (signed, on x86) char. Done in unsigned arithmetic, which wraps like the
// C code does in practice.
std::int64_t HashUpdate(std::int64_t v, signed char c) {
  const auto u = static_cast<std::uint64_t>(v);
  const auto sra = static_cast<std::uint64_t>(v >> 55);
  return static_cast<std::int64_t>(((u << 8) ^ sra) + static_cast<std::uint64_t>(c));
}

std::int64_t HashString(std::int64_t v, std::string_view s) {
  v = HashUpdate(v, static_cast<signed char>(s.size()));
  for (char c : s) v = HashUpdate(v, static_cast<signed char>(c));
  return v;
}

}  // namespace

const char* LcmName(Primitive p) {
  for (const PrimitiveName& e : kPrimitives) {
    if (e.primitive == p) return e.name;
  }
  return "?";
}

std::optional<Primitive> PrimitiveFromName(std::string_view name) {
  for (const PrimitiveName& e : kPrimitives) {
    if (name == e.name) return e.primitive;
  }
  return std::nullopt;
}

bool IsInteger(Primitive p) {
  return p == Primitive::kInt8 || p == Primitive::kInt16 || p == Primitive::kInt32 ||
         p == Primitive::kInt64;
}

std::string LcmStruct::full_name() const { return package.empty() ? name : package + "." + name; }

const LcmMember* LcmStruct::FindMember(std::string_view member) const {
  for (const LcmMember& m : members) {
    if (m.name == member) return &m;
  }
  return nullptr;
}

LcmParseError::LcmParseError(const std::string& origin, int line, const std::string& message)
    : std::runtime_error(origin + ":" + std::to_string(line) + ": " + message), line_(line) {}

std::vector<LcmStruct> ParseLcm(std::string_view text, const std::string& origin) {
  return Parser(text, origin).ParseFile();
}

std::uint64_t BaseHash(const LcmStruct& s) {
  std::int64_t v = 0x12345678;
  for (const LcmMember& m : s.members) {
    v = HashString(v, m.name);
    if (m.primitive) v = HashString(v, m.type_name);
    v = HashUpdate(v, static_cast<signed char>(m.dims.size()));
    for (const LcmDimension& d : m.dims) {
      v = HashUpdate(v, static_cast<signed char>(d.variable ? 1 : 0));  // LCM_CONST, LCM_VAR
      v = HashString(v, d.size);
    }
  }
  return static_cast<std::uint64_t>(v);
}

}  // namespace hilrig::exporter
