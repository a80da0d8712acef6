// Tokenizer and recursive-descent parser of 3D Tiles Styling expressions; the same
// grammar and error texts as client/src/style/parse.js (tests/data/style/cases.json).
#include <cmath>
#include <cstdlib>
#include <map>

#include "style_expr.h"

namespace merian::style {
namespace {

// Built-in functions and their argument counts [min, max] (spec "Built-in functions").
const std::map<std::string, std::pair<int, int>>& functions() {
  static const std::map<std::string, std::pair<int, int>> f = {
      {"color", {0, 2}}, {"rgb", {3, 3}}, {"rgba", {4, 4}}, {"hsl", {3, 3}}, {"hsla", {4, 4}},
      {"vec2", {1, 2}}, {"vec3", {1, 3}}, {"vec4", {1, 4}},
      {"regExp", {0, 2}}, {"isNaN", {1, 1}}, {"isFinite", {1, 1}}, {"Boolean", {1, 1}}, {"Number", {1, 1}},
      {"String", {1, 1}},
      {"abs", {1, 1}}, {"sqrt", {1, 1}}, {"cos", {1, 1}}, {"sin", {1, 1}}, {"tan", {1, 1}}, {"acos", {1, 1}},
      {"asin", {1, 1}}, {"atan", {1, 1}}, {"radians", {1, 1}}, {"degrees", {1, 1}}, {"sign", {1, 1}},
      {"floor", {1, 1}}, {"ceil", {1, 1}}, {"round", {1, 1}}, {"exp", {1, 1}}, {"log", {1, 1}},
      {"exp2", {1, 1}}, {"log2", {1, 1}}, {"fract", {1, 1}}, {"length", {1, 1}}, {"normalize", {1, 1}},
      {"atan2", {2, 2}}, {"pow", {2, 2}}, {"min", {2, 2}}, {"max", {2, 2}}, {"distance", {2, 2}},
      {"dot", {2, 2}}, {"cross", {2, 2}}, {"clamp", {3, 3}}, {"mix", {3, 3}}};
  return f;
}
const std::map<std::string, std::pair<int, int>> kMethods = {{"test", {1, 1}}, {"exec", {1, 1}}, {"toString", {0, 0}}};

const char* const kPunct[] = {"===", "!==", "<=", ">=", "&&", "||", "=~", "!~", "(", ")", "[", "]",
                              ",",   ".",   "?",  ":",  "!",  "+",  "-",  "*",  "/", "%", "<", ">"};

struct SyntaxFailure {
  size_t pos;
  std::string reason;
};

struct Token {
  enum T { Num, Str, Var, Id, Op, End } t;
  std::string v;                                    // Var: name, Id, Op
  double num = 0;                                   // Num
  std::vector<std::pair<bool, std::string>> parts;  // Str
  size_t pos = 0;
};

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_id_start(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' || c == '$'; }
bool is_id_part(char c) { return is_id_start(c) || is_digit(c); }
bool starts(const std::string& s, size_t i, const std::string& p) { return s.compare(i, p.size(), p) == 0; }

// ${name}, ${feature.name}, ${feature['name']} → the property name.
std::string variable_name(const std::string& body, size_t pos) {
  if (body.size() > 8 && starts(body, 0, "feature.")) return body.substr(8);
  if (body.size() >= 11 && starts(body, 0, "feature[") && (body[8] == '\'' || body[8] == '"') &&
      body[body.size() - 2] == body[8] && body.back() == ']')
    return body.substr(9, body.size() - 11);
  if (body.empty()) throw SyntaxFailure{pos, "empty variable ${}"};
  return body;
}

void append_utf8(std::string& s, unsigned cp) {
  if (cp < 0x80) {
    s += char(cp);
  } else if (cp < 0x800) {
    s += char(0xC0 | (cp >> 6));
    s += char(0x80 | (cp & 0x3F));
  } else {
    s += char(0xE0 | (cp >> 12));
    s += char(0x80 | ((cp >> 6) & 0x3F));
    s += char(0x80 | (cp & 0x3F));
  }
}

std::vector<Token> tokenize(const std::string& text) {
  std::vector<Token> tokens;
  size_t i = 0;
  const size_t n = text.size();
  while (i < n) {
    const char c = text[i];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') { ++i; continue; }
    const size_t start = i;
    if (c == '$' && i + 1 < n && text[i + 1] == '{') {
      const size_t end = text.find('}', i + 2);
      if (end == std::string::npos) throw SyntaxFailure{start, "unterminated variable ${"};
      tokens.push_back({Token::Var, variable_name(text.substr(i + 2, end - i - 2), start), 0, {}, start});
      i = end + 1;
      continue;
    }
    if (is_digit(c) || (c == '.' && i + 1 < n && is_digit(text[i + 1]))) {
      size_t j = i;
      while (j < n && is_digit(text[j])) ++j;
      if (j < n && text[j] == '.') {
        ++j;
        while (j < n && is_digit(text[j])) ++j;
      }
      if (j < n && (text[j] == 'e' || text[j] == 'E')) {
        size_t k = j + 1;
        if (k < n && (text[k] == '+' || text[k] == '-')) ++k;
        if (k < n && is_digit(text[k])) {
          while (k < n && is_digit(text[k])) ++k;
          j = k;
        }
      }
      const std::string lit = text.substr(i, j - i);
      i = j;
      if (i < n && is_id_part(text[i]))
        throw SyntaxFailure{i, std::string("unexpected '") + text[i] + "' after a number"};
      tokens.push_back({Token::Num, "", std::strtod(lit.c_str(), nullptr), {}, start});
      continue;
    }
    if (c == '"' || c == '\'') {
      std::vector<std::pair<bool, std::string>> parts;
      std::string s;
      ++i;
      for (;;) {
        if (i >= n) throw SyntaxFailure{start, "unterminated string"};
        const char d = text[i];
        if (d == c) { ++i; break; }
        if (d == '\\') {
          const char e = i + 1 < n ? text[i + 1] : '\0';
          bool hex4 = e == 'u' && i + 6 <= n;
          for (size_t k = i + 2; hex4 && k < i + 6; ++k) hex4 = std::isxdigit(static_cast<unsigned char>(text[k])) != 0;
          static const std::map<char, char> esc = {{'n', '\n'}, {'t', '\t'}, {'r', '\r'}, {'b', '\b'}, {'f', '\f'},
                                                   {'v', '\v'}, {'0', '\0'}, {'\\', '\\'}, {'\'', '\''}, {'"', '"'},
                                                   {'/', '/'}};
          if (hex4) {
            append_utf8(s, unsigned(std::strtoul(text.substr(i + 2, 4).c_str(), nullptr, 16)));
            i += 6;
          } else if (i + 1 < n && esc.count(e)) {
            s += esc.at(e);
            i += 2;
          } else {
            throw SyntaxFailure{i, "bad escape in string"};
          }
          continue;
        }
        if (d == '$' && i + 1 < n && text[i + 1] == '{') {
          const size_t end = text.find('}', i + 2);
          if (end == std::string::npos) throw SyntaxFailure{i, "unterminated variable ${"};
          if (!s.empty()) parts.push_back({false, s});
          s.clear();
          parts.push_back({true, variable_name(text.substr(i + 2, end - i - 2), i)});
          i = end + 1;
          continue;
        }
        s += d;
        ++i;
      }
      if (!s.empty() || parts.empty()) parts.push_back({false, s});
      Token t{Token::Str, "", 0, std::move(parts), start};
      tokens.push_back(std::move(t));
      continue;
    }
    if (is_id_start(c)) {
      size_t j = i;
      while (j < n && is_id_part(text[j])) ++j;
      tokens.push_back({Token::Id, text.substr(i, j - i), 0, {}, start});
      i = j;
      continue;
    }
    if (starts(text, i, "==") && !starts(text, i, "===")) throw SyntaxFailure{i, "'==' is not in the styling language, use '==='"};
    if (starts(text, i, "!=") && !starts(text, i, "!==")) throw SyntaxFailure{i, "'!=' is not in the styling language, use '!=='"};
    const char* p = nullptr;
    for (const char* q : kPunct)
      if (starts(text, i, q)) { p = q; break; }
    if (!p) throw SyntaxFailure{i, std::string("unexpected character '") + c + "'"};
    tokens.push_back({Token::Op, p, 0, {}, start});
    i += std::string(p).size();
  }
  tokens.push_back({Token::End, "", 0, {}, n});
  return tokens;
}

std::string describe(const Token& t) {
  switch (t.t) {
    case Token::End: return "the end";
    case Token::Str: return "a string";
    case Token::Num: return "a number";
    case Token::Var: return "${" + t.v + "}";
    default: return "'" + t.v + "'";
  }
}

// Binary operators by precedence, lowest first (ES5; =~ and !~ bind like ===).
const std::vector<std::vector<std::string>> kLevels = {
    {"||"}, {"&&"}, {"===", "!==", "=~", "!~"}, {"<", ">", "<=", ">="}, {"+", "-"}, {"*", "/", "%"}};

class Parser {
 public:
  explicit Parser(std::vector<Token> t) : tokens_(std::move(t)) {}

  NodePtr parse() {
    NodePtr e = conditional();
    if (peek().t != Token::End) throw SyntaxFailure{peek().pos, "expected the end, got " + describe(peek())};
    return e;
  }

 private:
  std::vector<Token> tokens_;
  size_t at_ = 0;

  const Token& peek() const { return tokens_[at_]; }
  const Token& next() { return tokens_[at_++]; }
  bool is_op(const char* v) const { return peek().t == Token::Op && peek().v == v; }
  void expect(const char* v) {
    if (!is_op(v)) throw SyntaxFailure{peek().pos, std::string("expected '") + v + "', got " + describe(peek())};
    next();
  }
  static NodePtr make(Node::K k, std::string name, std::vector<NodePtr> kids) {
    auto n = std::make_shared<Node>();
    n->k = k;
    n->name = std::move(name);
    n->kids = std::move(kids);
    return n;
  }
  static NodePtr literal(Value v) {
    auto n = std::make_shared<Node>();
    n->lit = std::move(v);
    return n;
  }

  std::vector<NodePtr> args(const std::string& name, std::pair<int, int> range, size_t pos) {
    expect("(");
    std::vector<NodePtr> out;
    if (!is_op(")")) {
      for (;;) {
        out.push_back(conditional());
        if (!is_op(",")) break;
        next();
      }
    }
    expect(")");
    const int got = int(out.size());
    if (got < range.first || got > range.second) {
      const std::string want = range.first == range.second ? std::to_string(range.first)
                                                            : std::to_string(range.first) + " to " + std::to_string(range.second);
      const bool one = range.first == 1 && range.second == 1;
      throw SyntaxFailure{pos, name + "() takes " + want + " argument" + (one ? "" : "s") + ", got " + std::to_string(got)};
    }
    return out;
  }

  NodePtr primary() {
    const Token tok = next();
    if (tok.t == Token::Num) return literal(Value::number(tok.num));
    if (tok.t == Token::Str) {
      auto n = std::make_shared<Node>();
      n->k = Node::K::Str;
      n->parts = tok.parts;
      return n;
    }
    if (tok.t == Token::Var) return make(Node::K::Var, tok.v, {});
    if (tok.t == Token::Op && tok.v == "(") {
      NodePtr e = conditional();
      expect(")");
      return e;
    }
    if (tok.t == Token::Id) {
      if (tok.v == "true") return literal(Value::boolean(true));
      if (tok.v == "false") return literal(Value::boolean(false));
      if (tok.v == "null") return literal(Value::null());
      if (tok.v == "undefined") return literal(Value::undefined());
      if (tok.v == "NaN") return literal(Value::number(NAN));
      if (tok.v == "Infinity") return literal(Value::number(INFINITY));
      if (tok.v == "Math") {
        expect(".");
        const Token m = next();
        if (m.t == Token::Id && m.v == "PI") return literal(Value::number(M_PI));
        if (m.t == Token::Id && m.v == "E") return literal(Value::number(M_E));
        throw SyntaxFailure{m.pos, "unknown constant Math." + m.v};
      }
      const auto f = functions().find(tok.v);
      if (f == functions().end()) throw SyntaxFailure{tok.pos, "unknown identifier '" + tok.v + "'"};
      if (!is_op("(")) throw SyntaxFailure{peek().pos, "expected '(' after " + tok.v + ", got " + describe(peek())};
      return make(Node::K::Call, tok.v, args(tok.v, f->second, tok.pos));
    }
    throw SyntaxFailure{tok.pos, "expected an operand, got " + describe(tok)};
  }

  NodePtr postfix() {
    NodePtr e = primary();
    for (;;) {
      if (is_op(".")) {
        next();
        const Token name = next();
        if (name.t != Token::Id) throw SyntaxFailure{name.pos, "expected a member name after '.', got " + describe(name)};
        if (is_op("(")) {
          const auto m = kMethods.find(name.v);
          if (m == kMethods.end()) throw SyntaxFailure{name.pos, "unknown method '" + name.v + "'"};
          std::vector<NodePtr> kids = {e};
          for (auto& a : args(name.v, m->second, name.pos)) kids.push_back(a);
          e = make(Node::K::Method, name.v, std::move(kids));
        } else {
          e = make(Node::K::Member, name.v, {e});
        }
      } else if (is_op("[")) {
        next();
        NodePtr i = conditional();
        expect("]");
        e = make(Node::K::Index, "", {e, i});
      } else {
        return e;
      }
    }
  }

  NodePtr unary() {
    if (is_op("!") || is_op("-") || is_op("+")) {
      const std::string op = next().v;
      return make(Node::K::Un, op, {unary()});
    }
    return postfix();
  }

  NodePtr binary(size_t level) {
    if (level == kLevels.size()) return unary();
    NodePtr a = binary(level + 1);
    for (;;) {
      const Token& t = peek();
      bool hit = false;
      if (t.t == Token::Op)
        for (const auto& op : kLevels[level]) hit = hit || t.v == op;
      if (!hit) return a;
      const std::string op = next().v;
      a = make(Node::K::Bin, op, {a, binary(level + 1)});
    }
  }

  NodePtr conditional() {
    NodePtr t = binary(0);
    if (!is_op("?")) return t;
    next();
    NodePtr a = conditional();
    expect(":");
    return make(Node::K::Cond, "", {t, a, conditional()});
  }
};

}  // namespace

ParseResult parse_expression(const std::string& text) {
  try {
    auto tokens = tokenize(text);
    if (tokens.size() == 1) return {nullptr, 1, "empty expression"};
    return {Parser(std::move(tokens)).parse(), 0, ""};
  } catch (const SyntaxFailure& f) {
    return {nullptr, int(f.pos) + 1, f.reason};
  }
}

ParseResult parse_expression(const nlohmann::json& value) {
  if (value.is_boolean() || value.is_number()) {
    auto n = std::make_shared<Node>();
    n->lit = value.is_boolean() ? Value::boolean(value.get<bool>()) : Value::number(value.get<double>());
    return {n, 0, ""};
  }
  if (!value.is_string()) return {nullptr, 1, "expected an expression string"};
  return parse_expression(value.get<std::string>());
}

}  // namespace merian::style
