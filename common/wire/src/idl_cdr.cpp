#include "fcs/idl_cdr.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>

namespace fcs::idl {

namespace {

struct Token {
  std::string text;
  int line;
};

// A // comment: where it starts and whether code precedes it on its line.
struct LineComment {
  std::size_t column;
  bool trailing;
  std::string text;  // without the slashes and the surrounding blanks
};

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<Token> tokenize(const std::string& s, std::map<int, LineComment>* comments = nullptr) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0, line_start = 0;
  bool code_on_line = false;
  const std::size_t n = s.size();
  while (i < n) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      ++i;
      line_start = i;
      code_on_line = false;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '/' && i + 1 < n && s[i + 1] == '/') {  // a line comment
      const std::size_t b = i;
      while (i < n && s[i] != '\n') ++i;
      if (comments != nullptr) (*comments)[line] = {b - line_start, code_on_line, trimmed(s.substr(b + 2, i - b - 2))};
    } else if (c == '#') {  // a preprocessor line
      while (i < n && s[i] != '\n') ++i;
    } else if (c == '/' && i + 1 < n && s[i + 1] == '*') {
      i += 2;
      while (i + 1 < n && !(s[i] == '*' && s[i + 1] == '/')) line += s[i++] == '\n' ? 1 : 0;
      i += 2;
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') {
      code_on_line = true;
      const std::size_t b = i;
      while (i < n && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_')) ++i;
      out.push_back({s.substr(b, i - b), line});
    } else if (c == ':' && i + 1 < n && s[i + 1] == ':') {
      code_on_line = true;
      out.push_back({"::", line});
      i += 2;
    } else if (c == '"') {
      code_on_line = true;
      const std::size_t b = i++;
      while (i < n && s[i] != '"') ++i;
      ++i;
      out.push_back({s.substr(b, i - b), line});
    } else {
      code_on_line = true;
      out.push_back({std::string(1, c), line});
      ++i;
    }
  }
  return out;
}

const Type* primitive(Kind k) {
  static const Type types[] = {
      {Kind::Bool, "boolean", {}, {}},
      {Kind::Octet, "octet", {}, {}},
      {Kind::Char, "char", {}, {}},
      {Kind::Int16, "short", {}, {}},
      {Kind::UInt16, "unsigned short", {}, {}},
      {Kind::Int32, "long", {}, {}},
      {Kind::UInt32, "unsigned long", {}, {}},
      {Kind::Int64, "long long", {}, {}},
      {Kind::UInt64, "unsigned long long", {}, {}},
      {Kind::Float32, "float", {}, {}},
      {Kind::Float64, "double", {}, {}},
      {Kind::String, "string", {}, {}},
  };
  for (const Type& t : types)
    if (t.kind == k) return &t;
  return nullptr;
}

}  // namespace

class Parser {
 public:
  Parser(const std::string& text, Schema& schema) : tokens_(tokenize(text, &comments_)), schema_(schema) {}

  void parse() {
    while (pos_ < tokens_.size()) definition();
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    const int line = pos_ < tokens_.size() ? tokens_[pos_].line : (tokens_.empty() ? 1 : tokens_.back().line);
    const std::string got = pos_ < tokens_.size() ? "'" + tokens_[pos_].text + "'" : "the end";
    throw IdlError("IDL line " + std::to_string(line) + ": expected " + what + ", got " + got);
  }
  bool at(const char* t) const { return pos_ < tokens_.size() && tokens_[pos_].text == t; }
  bool accept(const char* t) {
    if (!at(t)) return false;
    ++pos_;
    return true;
  }
  void expect(const char* t) {
    if (!accept(t)) fail(std::string("'") + t + "'");
  }
  std::string identifier() {
    if (pos_ >= tokens_.size() ||
        !(std::isalpha(static_cast<unsigned char>(tokens_[pos_].text[0])) || tokens_[pos_].text[0] == '_'))
      fail("a name");
    return tokens_[pos_++].text;
  }
  std::uint32_t number() {
    if (pos_ >= tokens_.size() || !std::isdigit(static_cast<unsigned char>(tokens_[pos_].text[0]))) fail("a number");
    return static_cast<std::uint32_t>(std::stoul(tokens_[pos_++].text, nullptr, 0));
  }
  std::string scope_prefix() const {
    std::string s;
    for (const auto& m : scope_) s += m + "::";
    return s;
  }

  // @name or @name(...): the names.
  std::vector<std::string> annotations() {
    std::vector<std::string> names;
    while (accept("@")) {
      names.push_back(identifier());
      if (accept("(")) {
        int depth = 1;
        while (pos_ < tokens_.size() && depth > 0) {
          if (at("(")) ++depth;
          if (at(")")) --depth;
          ++pos_;
        }
      }
    }
    return names;
  }

  // The trailing comment of `line`, with the comment-only lines below it that start in the same
  // column (a comment continued under itself).
  std::string comment_of(int line) const {
    const auto it = comments_.find(line);
    if (it == comments_.end() || !it->second.trailing) return "";
    std::string text = it->second.text;
    for (auto next = comments_.find(line + 1);
         next != comments_.end() && !next->second.trailing && next->second.column == it->second.column;
         next = comments_.find(next->first + 1)) {
      text += " " + next->second.text;
    }
    return text;
  }

  void definition() {
    annotations();
    if (accept("module")) {
      scope_.push_back(identifier());
      expect("{");
      while (!at("}")) {
        if (pos_ >= tokens_.size()) fail("'}'");
        definition();
      }
      expect("}");
      accept(";");
      scope_.pop_back();
    } else if (accept("struct")) {
      const std::string name = scope_prefix() + identifier();
      if (accept(";")) return;  // forward declaration
      auto t = std::make_unique<Type>();
      t->kind = Kind::Struct;
      t->name = name;
      if (accept(":")) fail("a struct without inheritance");
      expect("{");
      while (!accept("}")) member(*t);
      expect(";");
      schema_.defined_.push_back(t.get());
      schema_.types_[name] = std::move(t);
    } else if (accept("enum")) {
      auto t = std::make_unique<Type>();
      t->kind = Kind::Enum;
      t->name = scope_prefix() + identifier();
      expect("{");
      do {
        annotations();
        t->enumerators.push_back(identifier());
      } while (accept(","));
      expect("}");
      expect(";");
      schema_.defined_.push_back(t.get());
      schema_.types_[t->name] = std::move(t);
    } else if (accept("typedef")) {
      const Type* base = type_spec();
      const std::string name = scope_prefix() + identifier();
      if (at("[")) fail("a typedef without array dimensions");
      expect(";");
      auto t = std::make_unique<Type>(*base);
      schema_.types_[name] = std::move(t);
    } else if (accept("const")) {
      while (pos_ < tokens_.size() && !accept(";")) ++pos_;
    } else if (at("union") || at("bitmask") || at("bitset")) {
      fail("a struct, enum, typedef or module (unions, bitmasks and bitsets are not supported)");
    } else {
      fail("a definition");
    }
  }

  void member(Type& s) {
    const std::vector<std::string> before = annotations();
    string_bound_ = 0;
    const Type* t = type_spec();
    const std::uint32_t bound = string_bound_;
    std::vector<Member> declared;
    do {
      std::vector<std::string> names = annotations();
      names.insert(names.end(), before.begin(), before.end());
      Member m;
      m.name = identifier();
      m.type = t;
      m.string_bound = bound;
      m.key = std::find(names.begin(), names.end(), "key") != names.end();
      while (accept("[")) {
        m.dims.push_back(number());
        expect("]");
      }
      declared.push_back(std::move(m));
    } while (accept(","));
    const int line = tokens_[pos_ < tokens_.size() ? pos_ : tokens_.size() - 1].line;
    expect(";");
    for (Member& m : declared) {
      m.comment = comment_of(line);
      s.members.push_back(std::move(m));
    }
  }

  const Type* type_spec() {
    if (accept("boolean")) return primitive(Kind::Bool);
    if (accept("octet") || accept("uint8") || accept("int8")) return primitive(Kind::Octet);
    if (accept("char")) return primitive(Kind::Char);
    if (accept("float")) return primitive(Kind::Float32);
    if (accept("double")) return primitive(Kind::Float64);
    if (accept("short") || accept("int16")) return primitive(Kind::Int16);
    if (accept("uint16")) return primitive(Kind::UInt16);
    if (accept("int32")) return primitive(Kind::Int32);
    if (accept("uint32")) return primitive(Kind::UInt32);
    if (accept("int64")) return primitive(Kind::Int64);
    if (accept("uint64")) return primitive(Kind::UInt64);
    if (accept("unsigned")) {
      if (accept("short")) return primitive(Kind::UInt16);
      expect("long");
      return accept("long") ? primitive(Kind::UInt64) : primitive(Kind::UInt32);
    }
    if (accept("long")) {
      if (accept("double")) fail("a type other than long double");
      return accept("long") ? primitive(Kind::Int64) : primitive(Kind::Int32);
    }
    if (accept("string")) {
      if (accept("<")) {
        string_bound_ = number();
        expect(">");
      }
      return primitive(Kind::String);
    }
    if (at("sequence") || at("wstring") || at("map"))
      fail("a fixed-size type (sequences, wstrings and maps are not supported)");
    // A scoped name, resolved from the innermost enclosing module outwards.
    std::string name;
    bool absolute = accept("::");
    name = identifier();
    while (accept("::")) name += "::" + identifier();
    const std::size_t here = pos_;
    for (std::size_t depth = absolute ? 0 : scope_.size() + 1; depth-- > 0;) {
      std::string prefix;
      for (std::size_t k = 0; k < depth; ++k) prefix += scope_[k] + "::";
      const auto it = schema_.types_.find(prefix + name);
      if (it != schema_.types_.end()) return it->second.get();
    }
    pos_ = here - 1;
    fail("a known type (" + name + " is not defined before its use)");
  }

  std::map<int, LineComment> comments_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  std::vector<std::string> scope_;
  std::uint32_t string_bound_ = 0;  // of the string type_spec() read last
  Schema& schema_;
};

Schema::Schema(const std::string& text) {
  Parser p(text, *this);
  p.parse();
}

const Type* Schema::find(const std::string& qualified) const {
  const std::string name = qualified.rfind("::", 0) == 0 ? qualified.substr(2) : qualified;
  const auto it = types_.find(name);
  return it == types_.end() ? nullptr : it->second.get();
}

std::string element_path(const std::string& member_path, const std::vector<std::uint32_t>& dims, std::size_t k) {
  std::string path = member_path;
  if (dims.empty()) return path;
  // Row-major index per dimension.
  std::size_t rest = k;
  std::vector<std::size_t> idx(dims.size());
  for (std::size_t d = dims.size(); d-- > 0;) {
    idx[d] = rest % dims[d];
    rest /= dims[d];
  }
  for (std::size_t v : idx) path += "[" + std::to_string(v) + "]";
  return path;
}

namespace {

void flatten_into(const Type& t, const std::string& prefix, std::vector<Leaf>& out) {
  for (const Member& m : t.members) {
    std::size_t count = 1;
    for (std::uint32_t d : m.dims) count *= d;
    for (std::size_t k = 0; k < count; ++k) {
      const std::string path = element_path(prefix + m.name, m.dims, k);
      if (m.type->kind == Kind::Struct) {
        flatten_into(*m.type, path + ".", out);
      } else {
        out.push_back({path, m.type->kind, m.type->kind == Kind::Enum ? m.type : nullptr});
      }
    }
  }
}

class CdrReader {
 public:
  CdrReader(const std::uint8_t* p, std::size_t n, bool little) : p_(p), n_(n), little_(little) {}
  bool ok() const { return ok_; }
  std::uint64_t get(std::size_t size) {
    pos_ = (pos_ + size - 1) / size * size;  // align relative to the end of the encapsulation
    if (!ok_ || pos_ + size > n_) {
      ok_ = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (std::size_t k = 0; k < size; ++k) {
      const std::uint64_t byte = p_[pos_ + (little_ ? k : size - 1 - k)];
      v |= byte << (8 * k);
    }
    pos_ += size;
    return v;
  }
  std::string string() {
    const auto len = static_cast<std::size_t>(get(4));
    if (!ok_ || len > n_ - pos_) {
      ok_ = false;
      return {};
    }
    std::string s(reinterpret_cast<const char*>(p_ + pos_), len > 0 ? len - 1 : 0);  // without the NUL
    pos_ += len;
    return s;
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
  bool little_;
  bool ok_ = true;
};

void read_value(CdrReader& r, const Type& t, std::vector<Value>& out);

void read_struct(CdrReader& r, const Type& t, std::vector<Value>& out) {
  for (const Member& m : t.members) {
    std::size_t count = 1;
    for (std::uint32_t d : m.dims) count *= d;
    for (std::size_t k = 0; k < count && r.ok(); ++k) read_value(r, *m.type, out);
  }
}

void read_value(CdrReader& r, const Type& t, std::vector<Value>& out) {
  if (t.kind == Kind::Struct) return read_struct(r, t, out);
  Value v;
  v.kind = t.kind;
  switch (t.kind) {
    case Kind::Bool:
      v.b = r.get(1) != 0;
      break;
    case Kind::Octet:
    case Kind::Char:
      v.u = r.get(1);
      break;
    case Kind::Int16:
      v.i = static_cast<std::int16_t>(r.get(2));
      break;
    case Kind::UInt16:
      v.u = r.get(2);
      break;
    case Kind::Int32:
      v.i = static_cast<std::int32_t>(r.get(4));
      break;
    case Kind::UInt32:
      v.u = r.get(4);
      break;
    case Kind::Int64:
      v.i = static_cast<std::int64_t>(r.get(8));
      break;
    case Kind::UInt64:
      v.u = r.get(8);
      break;
    case Kind::Float32: {
      const auto bits = static_cast<std::uint32_t>(r.get(4));
      float f;
      std::memcpy(&f, &bits, 4);
      v.f = f;
      break;
    }
    case Kind::Float64: {
      const std::uint64_t bits = r.get(8);
      std::memcpy(&v.f, &bits, 8);
      break;
    }
    case Kind::String:
      v.s = r.string();
      break;
    case Kind::Enum: {
      v.u = r.get(4);
      v.s = v.u < t.enumerators.size() ? t.enumerators[v.u] : std::to_string(v.u);
      break;
    }
    case Kind::Struct:
      break;
  }
  out.push_back(std::move(v));
}

class CdrWriter {
 public:
  void put(std::uint64_t v, std::size_t size) {
    while (bytes_.size() % size != 0) bytes_.push_back(0);  // aligned like the reader
    for (std::size_t k = 0; k < size; ++k) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  void string(const std::string& s) {
    put(s.size() + 1, 4);
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
  }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

void write_value(CdrWriter& w, const Leaf& leaf, const Value& v) {
  if (v.kind != leaf.kind) throw IdlError(leaf.path + ": a value of another kind");
  switch (v.kind) {
    case Kind::Bool:
      return w.put(v.b ? 1 : 0, 1);
    case Kind::Octet:
    case Kind::Char:
      return w.put(v.u, 1);
    case Kind::Int16:
      return w.put(static_cast<std::uint64_t>(v.i), 2);
    case Kind::UInt16:
      return w.put(v.u, 2);
    case Kind::Int32:
      return w.put(static_cast<std::uint64_t>(v.i), 4);
    case Kind::UInt32:
      return w.put(v.u, 4);
    case Kind::Int64:
      return w.put(static_cast<std::uint64_t>(v.i), 8);
    case Kind::UInt64:
      return w.put(v.u, 8);
    case Kind::Float32: {
      const auto f = static_cast<float>(v.f);
      std::uint32_t bits;
      std::memcpy(&bits, &f, 4);
      return w.put(bits, 4);
    }
    case Kind::Float64: {
      std::uint64_t bits;
      std::memcpy(&bits, &v.f, 8);
      return w.put(bits, 8);
    }
    case Kind::String:
      return w.string(v.s);
    case Kind::Enum: {
      const auto& names = leaf.enum_type->enumerators;
      for (std::size_t k = 0; k < names.size(); ++k)
        if (names[k] == v.s) return w.put(k, 4);
      throw IdlError(leaf.path + ": '" + v.s + "' is not an enumerator of " + leaf.enum_type->name);
    }
    case Kind::Struct:
      break;
  }
}

}  // namespace

std::vector<std::uint8_t> encode(const Type& root, const std::vector<Value>& values) {
  const std::vector<Leaf> leaves = flatten(root);
  if (values.size() != leaves.size())
    throw IdlError(root.name + ": " + std::to_string(values.size()) + " values for " + std::to_string(leaves.size()) +
                   " leaves");
  CdrWriter w;
  for (std::size_t k = 0; k < leaves.size(); ++k) write_value(w, leaves[k], values[k]);
  std::vector<std::uint8_t> out(4 + w.bytes().size(), 0);
  out[1] = 0x01;  // encapsulation 00 01 00 00: XCDR1 plain CDR, little endian
  std::copy(w.bytes().begin(), w.bytes().end(), out.begin() + 4);
  return out;
}

std::vector<Leaf> flatten(const Type& root) {
  std::vector<Leaf> out;
  flatten_into(root, "", out);
  return out;
}

bool decode(const Type& root, const std::uint8_t* data, std::size_t size, std::vector<Value>& out) {
  out.clear();
  // Encapsulation: 0x00 0x00 CDR big endian, 0x00 0x01 CDR little endian (XCDR1 plain).
  if (size < 4 || data[0] != 0x00 || data[1] > 0x01) return false;
  CdrReader r(data + 4, size - 4, data[1] == 0x01);
  read_struct(r, root, out);
  return r.ok();
}

}  // namespace fcs::idl
