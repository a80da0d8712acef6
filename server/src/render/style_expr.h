// 3D Tiles Styling expressions (3D Tiles 1.1 specification, Styling, "Expressions"):
// the ES5 subset the spec allows, parsed once and evaluated per feature. The same
// grammar, types and built-in functions as client/src/style/{parse,evaluate}.js; both
// are held to tests/data/style/cases.json, error texts included.
#pragma once
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace merian::style {

struct Regex {
  std::string src, flags;
  std::regex re;
};

// undefined, null, boolean, number, string, vec2..vec4 (colours are vec4), regExp.
struct Value {
  enum class Kind { Undefined, Null, Boolean, Number, String, Vec, RegExp };
  Kind kind = Kind::Undefined;
  bool b = false;
  double num = 0;
  std::string str;
  std::array<double, 4> v{};
  int n = 0;  // vector size
  std::shared_ptr<const Regex> re;

  static Value undefined() { return {}; }
  static Value null() { Value x; x.kind = Kind::Null; return x; }
  static Value boolean(bool b) { Value x; x.kind = Kind::Boolean; x.b = b; return x; }
  static Value number(double d) { Value x; x.kind = Kind::Number; x.num = d; return x; }
  static Value string(std::string s) { Value x; x.kind = Kind::String; x.str = std::move(s); return x; }
  static Value vec(std::initializer_list<double> c);
  static Value vec(const double* c, int n);
};

struct Node {
  enum class K { Lit, Str, Var, Un, Bin, Cond, Call, Member, Index, Method };
  K k = K::Lit;
  Value lit;                                           // Lit
  std::vector<std::pair<bool, std::string>> parts;     // Str: (is a ${name}, text or name)
  std::string name;                                    // Var, Call (function), Member, Method; Un/Bin: operator
  std::vector<std::shared_ptr<const Node>> kids;       // operands; Call: arguments; Method: object, arguments
};
using NodePtr = std::shared_ptr<const Node>;

struct ParseResult {
  NodePtr ast;      // null on failure
  int col = 0;      // 1-based column of the failure
  std::string reason;
};
ParseResult parse_expression(const std::string& text);
// Literal JSON booleans and numbers are expressions too (spec: "show": true).
ParseResult parse_expression(const nlohmann::json& value);

// The value of ${name}: a define or the feature's property.
using Lookup = std::function<Value(const std::string&)>;

struct EvalResult {
  Value value;
  std::string error;  // the reason, empty on success
};
EvalResult evaluate(const Node& ast, const Lookup& lookup);

std::string type_name(const Value& v);
std::string to_string(const Value& v);  // ES5 String(v); vectors "(x, y, z)"
double to_number(const Value& v);       // ES5 Number(v)
bool to_boolean(const Value& v);        // ES5 Boolean(v)
std::string js_number(double x);        // Number.prototype.toString()

// A property-table value (JSON as the tile reader gives it) → a styling value.
Value from_property(const nlohmann::json& v);
// The case files' JSON form of a value (NaN, ±Infinity, undefined have no JSON literal).
nlohmann::json encode_value(const Value& v);
// A CSS colour string → rgba in [0, 1] (client/src/style/css_color.js).
std::optional<std::array<double, 4>> parse_css_color(const std::string& s);
std::array<double, 3> hsl_to_rgb(double h, double s, double l);

// Internal: a failure while evaluating (caught by evaluate and feature styles).
struct EvalFailure {
  std::string reason;
};

}  // namespace merian::style
