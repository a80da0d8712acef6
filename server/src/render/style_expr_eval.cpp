// Evaluation of 3D Tiles Styling expressions: the types, operators and built-in
// functions of the spec as client/src/style/evaluate.js has them, with the same error
// texts (tests/data/style/cases.json). Numbers print as ES5 Number.prototype.toString.
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <unordered_map>

#include "style_expr.h"

namespace merian::style {

Value Value::vec(std::initializer_list<double> c) {
  Value x;
  x.kind = Kind::Vec;
  for (double d : c) x.v[size_t(x.n++)] = d;
  return x;
}
Value Value::vec(const double* c, int n) {
  Value x;
  x.kind = Kind::Vec;
  x.n = n;
  for (int i = 0; i < n; ++i) x.v[size_t(i)] = c[i];
  return x;
}

namespace {

using K = Value::Kind;

[[noreturn]] void fail(const std::string& reason) { throw EvalFailure{reason}; }

bool is_num(const Value& v) { return v.kind == K::Number; }
bool is_vec(const Value& v) { return v.kind == K::Vec; }

// NaN-propagating min/max (Math.min/Math.max); Math.round (halves towards +infinity).
double min_n(double a, double b) { return std::isnan(a) || std::isnan(b) ? NAN : a < b ? a : b; }
double max_n(double a, double b) { return std::isnan(a) || std::isnan(b) ? NAN : a > b ? a : b; }
double round_n(double x) {
  const double r = std::floor(x);
  return x - r >= 0.5 ? r + 1 : r;
}
double sign_n(double x) { return std::isnan(x) ? NAN : x > 0 ? 1 : x < 0 ? -1 : x; }

template <class F>
Value zip(const std::string& what, const Value& a, const Value& b, F f, bool scalar) {
  if (is_num(a) && is_num(b)) return Value::number(f(a.num, b.num));
  double c[4];
  if (is_vec(a) && is_vec(b) && a.n == b.n) {
    for (int i = 0; i < a.n; ++i) c[i] = f(a.v[size_t(i)], b.v[size_t(i)]);
    return Value::vec(c, a.n);
  }
  if (scalar && is_vec(a) && is_num(b)) {
    for (int i = 0; i < a.n; ++i) c[i] = f(a.v[size_t(i)], b.num);
    return Value::vec(c, a.n);
  }
  if (scalar && is_num(a) && is_vec(b)) {
    for (int i = 0; i < b.n; ++i) c[i] = f(a.num, b.v[size_t(i)]);
    return Value::vec(c, b.n);
  }
  fail(what + " needs numbers or vectors of one size, got " + type_name(a) + " and " + type_name(b));
}

template <class F>
Value map1(const std::string& what, const Value& a, F f) {
  if (is_num(a)) return Value::number(f(a.num));
  if (is_vec(a)) {
    double c[4];
    for (int i = 0; i < a.n; ++i) c[i] = f(a.v[size_t(i)]);
    return Value::vec(c, a.n);
  }
  fail(what + " needs a number or vector, got " + type_name(a));
}

double num(const std::string& what, const Value& v) {
  if (!is_num(v)) fail(what + " needs numbers, got " + type_name(v));
  return v.num;
}
const std::string& str(const std::string& what, const Value& v) {
  if (v.kind != K::String) fail(what + " needs a string, got " + type_name(v));
  return v.str;
}
double len(const Value& v) {
  double s = 0;
  for (int i = 0; i < v.n; ++i) s += v.v[size_t(i)] * v.v[size_t(i)];
  return std::sqrt(s);
}

bool strict_equal(const Value& a, const Value& b) {
  if (type_name(a) != type_name(b)) return false;
  switch (a.kind) {
    case K::Undefined: case K::Null: return true;
    case K::Boolean: return a.b == b.b;
    case K::Number: return a.num == b.num;
    case K::String: return a.str == b.str;
    case K::Vec:
      for (int i = 0; i < a.n; ++i)
        if (!(a.v[size_t(i)] == b.v[size_t(i)])) return false;
      return true;
    case K::RegExp: return a.re->src == b.re->src && a.re->flags == b.re->flags;
  }
  return false;
}

Value vec_n(int n, const std::vector<Value>& args) {
  if (args.size() == 1 && is_num(args[0])) {
    double c[4] = {args[0].num, args[0].num, args[0].num, args[0].num};
    return Value::vec(c, n);
  }
  std::vector<double> c;
  for (const Value& a : args) {
    if (is_num(a)) c.push_back(a.num);
    else if (is_vec(a)) for (int i = 0; i < a.n; ++i) c.push_back(a.v[size_t(i)]);
    else fail("vec" + std::to_string(n) + "() needs numbers or vectors, got " + type_name(a));
  }
  if (int(c.size()) != n)
    fail("vec" + std::to_string(n) + "() needs " + std::to_string(n) + " components, got " + std::to_string(c.size()));
  return Value::vec(c.data(), n);
}

// A style's regExp('…') is the same pattern for every feature, and building a
// std::regex dominated the cost of a style that uses one. A compiled pattern is
// immutable, so one per thread and (flags, source) changes no result. Invalid
// patterns are not kept: each evaluation still fails with its reason. The cache
// is bounded by starting over, for styles that build patterns from properties.
Value make_regexp(const std::string& src, const std::string& flags) {
  if (!(flags.empty() || flags == "i")) fail("regExp() supports the flag 'i' only, got '" + flags + "'");
  thread_local std::unordered_map<std::string, std::shared_ptr<const Regex>> compiled;
  const std::string key = flags + '/' + src;
  auto it = compiled.find(key);
  if (it == compiled.end()) {
    auto r = std::make_shared<Regex>();
    r->src = src;
    r->flags = flags;
    try {
      auto f = std::regex::ECMAScript;
      if (flags == "i") f |= std::regex::icase;
      r->re = std::regex(src, f);
    } catch (const std::regex_error&) {
      fail("regExp(): invalid pattern '" + src + "'");
    }
    if (compiled.size() >= 256) compiled.clear();
    it = compiled.emplace(key, std::move(r)).first;
  }
  Value v;
  v.kind = K::RegExp;
  v.re = it->second;
  return v;
}

Value call(const std::string& fn, const std::vector<Value>& a) {
  const std::string what = fn + "()";
  if (fn == "color") {
    if (a.empty()) return Value::vec({1, 1, 1, 1});
    auto rgba = parse_css_color(str(what, a[0]));
    if (!rgba) fail("color(): not a CSS colour: '" + a[0].str + "'");
    if (a.size() == 2) (*rgba)[3] = num(what, a[1]);
    return Value::vec(rgba->data(), 4);
  }
  if (fn == "rgb" || fn == "rgba") {
    const double r = num(what, a[0]) / 255, g = num(what, a[1]) / 255, b = num(what, a[2]) / 255;
    return Value::vec({r, g, b, fn == "rgba" ? num(what, a[3]) : 1.0});
  }
  if (fn == "hsl" || fn == "hsla") {
    const double h = num(what, a[0]), s = num(what, a[1]), l = num(what, a[2]);
    const auto c = hsl_to_rgb(h, s, l);
    return Value::vec({c[0], c[1], c[2], fn == "hsla" ? num(what, a[3]) : 1.0});
  }
  if (fn == "vec2") return vec_n(2, a);
  if (fn == "vec3") return vec_n(3, a);
  if (fn == "vec4") return vec_n(4, a);
  if (fn == "regExp") return a.empty() ? make_regexp("", "") : make_regexp(str(what, a[0]), a.size() > 1 ? str(what, a[1]) : "");
  if (fn == "isNaN") return Value::boolean(std::isnan(to_number(a[0])));
  if (fn == "isFinite") return Value::boolean(std::isfinite(to_number(a[0])));
  if (fn == "Boolean") return Value::boolean(to_boolean(a[0]));
  if (fn == "Number") return Value::number(to_number(a[0]));
  if (fn == "String") return Value::string(to_string(a[0]));
  if (fn == "atan2") return zip(what, a[0], a[1], [](double y, double x) { return std::atan2(y, x); }, false);
  if (fn == "pow") return zip(what, a[0], a[1], [](double x, double y) { return std::pow(x, y); }, false);
  if (fn == "min") return zip(what, a[0], a[1], min_n, true);
  if (fn == "max") return zip(what, a[0], a[1], max_n, true);
  if (fn == "clamp") return zip(what, zip(what, a[0], a[1], max_n, true), a[2], min_n, true);
  if (fn == "mix") {
    const Value &x = a[0], &y = a[1], &t = a[2];
    const bool same = is_vec(x) && is_vec(y) && x.n == y.n;
    const bool ok = (is_num(x) && is_num(y) && is_num(t)) || (same && (is_num(t) || (is_vec(t) && t.n == x.n)));
    if (!ok) fail("mix() needs numbers or vectors of one size, got " + type_name(x) + ", " + type_name(y) + " and " + type_name(t));
    if (is_num(x)) return Value::number(x.num + (y.num - x.num) * t.num);
    double c[4];
    for (int i = 0; i < x.n; ++i) {
      const double w = is_num(t) ? t.num : t.v[size_t(i)];
      c[i] = x.v[size_t(i)] + (y.v[size_t(i)] - x.v[size_t(i)]) * w;
    }
    return Value::vec(c, x.n);
  }
  if (fn == "length") {
    if (is_num(a[0])) return Value::number(std::fabs(a[0].num));
    if (is_vec(a[0])) return Value::number(len(a[0]));
    fail("length() needs a number or vector, got " + type_name(a[0]));
  }
  if (fn == "normalize") {
    if (is_num(a[0])) return Value::number(sign_n(a[0].num));
    if (is_vec(a[0])) {
      const double l = len(a[0]);
      return map1(what, a[0], [l](double x) { return x / l; });
    }
    fail("normalize() needs a number or vector, got " + type_name(a[0]));
  }
  if (fn == "distance") {
    const Value d = zip(what, a[0], a[1], [](double x, double y) { return x - y; }, false);
    return Value::number(is_num(d) ? std::fabs(d.num) : len(d));
  }
  if (fn == "dot") {
    const Value p = zip(what, a[0], a[1], [](double x, double y) { return x * y; }, false);
    if (is_num(p)) return p;
    double s = 0;
    for (int i = 0; i < p.n; ++i) s += p.v[size_t(i)];
    return Value::number(s);
  }
  if (fn == "cross") {
    if (!is_vec(a[0]) || !is_vec(a[1]) || a[0].n != 3 || a[1].n != 3)
      fail("cross() needs two vec3, got " + type_name(a[0]) + " and " + type_name(a[1]));
    const auto &p = a[0].v, &q = a[1].v;
    return Value::vec({p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]});
  }
  double (*f)(double) = nullptr;
  if (fn == "abs") f = [](double x) { return std::fabs(x); };
  else if (fn == "sqrt") f = [](double x) { return std::sqrt(x); };
  else if (fn == "cos") f = [](double x) { return std::cos(x); };
  else if (fn == "sin") f = [](double x) { return std::sin(x); };
  else if (fn == "tan") f = [](double x) { return std::tan(x); };
  else if (fn == "acos") f = [](double x) { return std::acos(x); };
  else if (fn == "asin") f = [](double x) { return std::asin(x); };
  else if (fn == "atan") f = [](double x) { return std::atan(x); };
  else if (fn == "radians") f = [](double x) { return x * M_PI / 180; };
  else if (fn == "degrees") f = [](double x) { return x * 180 / M_PI; };
  else if (fn == "sign") f = sign_n;
  else if (fn == "floor") f = [](double x) { return std::floor(x); };
  else if (fn == "ceil") f = [](double x) { return std::ceil(x); };
  else if (fn == "round") f = round_n;
  else if (fn == "exp") f = [](double x) { return std::exp(x); };
  else if (fn == "log") f = [](double x) { return std::log(x); };
  else if (fn == "exp2") f = [](double x) { return std::pow(2.0, x); };
  else if (fn == "log2") f = [](double x) { return std::log2(x); };
  else if (fn == "fract") f = [](double x) { return x - std::floor(x); };
  else fail("unknown function " + fn);
  return map1(what, a[0], f);
}

int component(const std::string& name) {
  static const std::string names = "xyzw", colours = "rgba";
  if (name.size() != 1) return -1;
  auto i = names.find(name[0]);
  if (i == std::string::npos) i = colours.find(name[0]);
  return i == std::string::npos ? -1 : int(i);
}

Value binary(const std::string& op, const Value& a, const Value& b) {
  if (op == "===") return Value::boolean(strict_equal(a, b));
  if (op == "!==") return Value::boolean(!strict_equal(a, b));
  if (op == "<" || op == ">" || op == "<=" || op == ">=") {
    if (!is_num(a) || !is_num(b)) fail("operator '" + op + "' needs numbers, got " + type_name(a) + " and " + type_name(b));
    const double x = a.num, y = b.num;
    return Value::boolean(op == "<" ? x < y : op == ">" ? x > y : op == "<=" ? x <= y : x >= y);
  }
  if (op == "+") {
    if (a.kind == K::String || b.kind == K::String) return Value::string(to_string(a) + to_string(b));
    return zip("operator '+'", a, b, [](double x, double y) { return x + y; }, false);
  }
  if (op == "-") return zip("operator '-'", a, b, [](double x, double y) { return x - y; }, false);
  if (op == "*") return zip("operator '*'", a, b, [](double x, double y) { return x * y; }, true);
  if (op == "/") {
    if (is_num(a) && is_vec(b)) fail("operator '/' needs numbers or vectors of one size, got number and " + type_name(b));
    return zip("operator '/'", a, b, [](double x, double y) { return x / y; }, true);
  }
  if (op == "%") return zip("operator '%'", a, b, [](double x, double y) { return std::fmod(x, y); }, false);
  if (op == "=~" || op == "!~") {
    bool hit = false;
    if (a.kind == K::RegExp && b.kind == K::String) hit = std::regex_search(b.str, a.re->re);
    else if (a.kind == K::String && b.kind == K::RegExp) hit = std::regex_search(a.str, b.re->re);
    else fail("operator '" + op + "' needs a regExp and a string, got " + type_name(a) + " and " + type_name(b));
    return Value::boolean(op == "=~" ? hit : !hit);
  }
  fail("unknown operator '" + op + "'");
}

Value eval(const Node& n, const Lookup& lookup) {
  switch (n.k) {
    case Node::K::Lit: return n.lit;
    case Node::K::Str: {
      std::string s;
      for (const auto& [is_var, text] : n.parts) s += is_var ? to_string(lookup(text)) : text;
      return Value::string(std::move(s));
    }
    case Node::K::Var: return lookup(n.name);
    case Node::K::Un: {
      const Value a = eval(*n.kids[0], lookup);
      if (n.name == "!") {
        if (a.kind != K::Boolean) fail("operator '!' needs a boolean, got " + type_name(a));
        return Value::boolean(!a.b);
      }
      if (n.name == "-") return map1("operator '-'", a, [](double x) { return -x; });
      return map1("operator '+'", a, [](double x) { return x; });
    }
    case Node::K::Bin: {
      if (n.name == "&&" || n.name == "||") {
        const Value a = eval(*n.kids[0], lookup);
        if (a.kind != K::Boolean) fail("operator '" + n.name + "' needs booleans, got " + type_name(a));
        if (n.name == "&&" ? !a.b : a.b) return a;
        const Value b = eval(*n.kids[1], lookup);
        if (b.kind != K::Boolean) fail("operator '" + n.name + "' needs booleans, got " + type_name(b));
        return b;
      }
      return binary(n.name, eval(*n.kids[0], lookup), eval(*n.kids[1], lookup));
    }
    case Node::K::Cond: {
      const Value t = eval(*n.kids[0], lookup);
      if (t.kind != K::Boolean) fail("'?' needs a boolean test, got " + type_name(t));
      return eval(*n.kids[t.b ? 1 : 2], lookup);
    }
    case Node::K::Member: {
      const Value a = eval(*n.kids[0], lookup);
      const int i = component(n.name);
      if (is_vec(a) && i >= 0 && i < a.n) return Value::number(a.v[size_t(i)]);
      fail(type_name(a) + " has no member '" + n.name + "'");
    }
    case Node::K::Index: {
      const Value a = eval(*n.kids[0], lookup), i = eval(*n.kids[1], lookup);
      if (is_vec(a) && is_num(i) && i.num == std::floor(i.num) && i.num >= 0 && i.num < a.n) return Value::number(a.v[size_t(i.num)]);
      fail(type_name(a) + " has no element [" + to_string(i) + "]");
    }
    case Node::K::Method: {
      const Value a = eval(*n.kids[0], lookup);
      std::vector<Value> args;
      for (size_t k = 1; k < n.kids.size(); ++k) args.push_back(eval(*n.kids[k], lookup));
      if (n.name == "toString") return Value::string(to_string(a));
      if (a.kind != K::RegExp) fail(type_name(a) + " has no method '" + n.name + "'");
      const std::string& s = str(n.name + "()", args[0]);
      if (n.name == "test") return Value::boolean(std::regex_search(s, a.re->re));
      std::smatch m;
      if (!std::regex_search(s, m, a.re->re)) return Value::null();
      if (m.size() < 2 || !m[1].matched) return Value::undefined();
      return Value::string(m[1].str());
    }
    case Node::K::Call: {
      std::vector<Value> args;
      for (const auto& k : n.kids) args.push_back(eval(*k, lookup));
      return call(n.name, args);
    }
  }
  fail("unknown node");
}

}  // namespace

EvalResult evaluate(const Node& ast, const Lookup& lookup) {
  try {
    return {eval(ast, lookup), ""};
  } catch (const EvalFailure& f) {
    return {Value::undefined(), f.reason};
  }
}

std::string type_name(const Value& v) {
  switch (v.kind) {
    case K::Undefined: return "undefined";
    case K::Null: return "null";
    case K::Boolean: return "boolean";
    case K::Number: return "number";
    case K::String: return "string";
    case K::Vec: return "vec" + std::to_string(v.n);
    case K::RegExp: return "regExp";
  }
  return "undefined";
}

// ECMA-262 5.1 §9.8.1: the shortest digits that round-trip (std::to_chars gives
// them), laid out in fixed notation for exponents -7 < n <= 21, else as d.ddde±n.
std::string js_number(double x) {
  if (std::isnan(x)) return "NaN";
  if (x == 0) return "0";
  if (std::isinf(x)) return x > 0 ? "Infinity" : "-Infinity";
  std::string sign = x < 0 ? "-" : "";
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, std::fabs(x), std::chars_format::scientific);
  const std::string sci(buf, r.ptr);
  const size_t e = sci.find('e');
  std::string digits;
  for (size_t i = 0; i < e; ++i)
    if (sci[i] != '.') digits += sci[i];
  const int k = int(digits.size());
  const int n = std::atoi(sci.c_str() + e + 1) + 1;
  if (k <= n && n <= 21) return sign + digits + std::string(size_t(n - k), '0');
  if (0 < n && n <= 21) return sign + digits.substr(0, size_t(n)) + "." + digits.substr(size_t(n));
  if (-6 < n && n <= 0) return sign + "0." + std::string(size_t(-n), '0') + digits;
  const std::string exp = (n - 1 >= 0 ? "+" : "-") + std::to_string(std::abs(n - 1));
  return sign + digits.substr(0, 1) + (k > 1 ? "." + digits.substr(1) : "") + "e" + exp;
}

std::string to_string(const Value& v) {
  switch (v.kind) {
    case K::Undefined: return "undefined";
    case K::Null: return "null";
    case K::Boolean: return v.b ? "true" : "false";
    case K::Number: return js_number(v.num);
    case K::String: return v.str;
    case K::Vec: {
      std::string s = "(";
      for (int i = 0; i < v.n; ++i) s += (i ? ", " : "") + js_number(v.v[size_t(i)]);
      return s + ")";
    }
    case K::RegExp: return "/" + (v.re->src.empty() ? std::string("(?:)") : v.re->src) + "/" + v.re->flags;
  }
  return "";
}

double to_number(const Value& v) {
  switch (v.kind) {
    case K::Number: return v.num;
    case K::Boolean: return v.b ? 1 : 0;
    case K::Null: return 0;
    case K::String: {
      static const std::regex dec("^[+-]?(\\d+\\.?\\d*|\\.\\d+)([eE][+-]?\\d+)?$"), hex("^0[xX][0-9a-fA-F]+$");
      const char* ws = " \t\n\r\f\v";
      const size_t a = v.str.find_first_not_of(ws);
      if (a == std::string::npos) return 0;
      const std::string s = v.str.substr(a, v.str.find_last_not_of(ws) - a + 1);
      if (s == "Infinity" || s == "+Infinity") return INFINITY;
      if (s == "-Infinity") return -INFINITY;
      if (std::regex_match(s, hex)) {
        double d = 0;
        for (size_t i = 2; i < s.size(); ++i) d = d * 16 + std::stoi(s.substr(i, 1), nullptr, 16);
        return d;
      }
      if (std::regex_match(s, dec)) return std::strtod(s.c_str(), nullptr);
      return NAN;
    }
    default: return NAN;
  }
}

bool to_boolean(const Value& v) {
  switch (v.kind) {
    case K::Boolean: return v.b;
    case K::Number: return v.num != 0 && !std::isnan(v.num);
    case K::String: return !v.str.empty();
    case K::Undefined: case K::Null: return false;
    default: return true;
  }
}

Value from_property(const nlohmann::json& v) {
  if (v.is_null()) return Value::null();
  if (v.is_boolean()) return Value::boolean(v.get<bool>());
  if (v.is_number()) return Value::number(v.get<double>());
  if (v.is_string()) return Value::string(v.get<std::string>());
  if (v.is_array()) {
    bool numbers = v.size() >= 2 && v.size() <= 4;
    for (const auto& x : v) numbers = numbers && x.is_number();
    if (numbers) {
      double c[4];
      for (size_t i = 0; i < v.size(); ++i) c[i] = v[i].get<double>();
      return Value::vec(c, int(v.size()));
    }
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + to_string(from_property(v[i]));
    return Value::string(s);
  }
  return Value::undefined();
}

nlohmann::json encode_value(const Value& v) {
  using nlohmann::json;
  switch (v.kind) {
    case K::Undefined: return {{"undefined", true}};
    case K::Null: return nullptr;
    case K::Boolean: return v.b;
    case K::Number: return std::isfinite(v.num) ? json(v.num) : json{{"number", js_number(v.num)}};
    case K::String: return v.str;
    case K::Vec: return {{"vec" + std::to_string(v.n), std::vector<double>(v.v.begin(), v.v.begin() + v.n)}};
    case K::RegExp: return {{"regExp", {v.re->src, v.re->flags}}};
  }
  return nullptr;
}

}  // namespace merian::style
