#include "feature_style.h"

#include <functional>
#include <set>

namespace merian::style {
namespace {

using nlohmann::json;

std::string at(const std::string& name, const std::string& path) {
  return "style \"" + name + "\": features" + (path.empty() ? "" : "." + path);
}

NodePtr compile_value(const json& v, const std::string& where, std::vector<std::string>& errors) {
  ParseResult r = parse_expression(v);
  if (!r.ast) errors.push_back(where + ": col " + std::to_string(r.col) + ": " + r.reason);
  return r.ast;
}

Compiled compile_property(const json& v, const std::string& where, std::vector<std::string>& errors) {
  Compiled c;
  if (v.is_object()) {
    if (v.size() != 1 || !v.contains("conditions") || !v["conditions"].is_array()) {
      errors.push_back(where + ": expected an expression or {\"conditions\": [[condition, expression], …]}");
      return c;
    }
    c.has_conditions = true;
    const json& list = v["conditions"];
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string p = where + ".conditions[" + std::to_string(i) + "]";
      if (!list[i].is_array() || list[i].size() != 2) {
        errors.push_back(p + ": expected [condition, expression]");
        continue;
      }
      c.conditions.emplace_back(compile_value(list[i][0], p + "[0]", errors), compile_value(list[i][1], p + "[1]", errors));
    }
    return c;
  }
  c.expr = compile_value(v, where, errors);
  return c;
}

void references(const Node& n, std::set<std::string>& out) {
  if (n.k == Node::K::Var) out.insert(n.name);
  if (n.k == Node::K::Str)
    for (const auto& [is_var, text] : n.parts)
      if (is_var) out.insert(text);
  for (const auto& k : n.kids) references(*k, out);
}

}  // namespace

const std::map<std::string, std::string>& feature_properties() {
  static const std::map<std::string, std::string> p = {
      {"show", "boolean"},     {"color", "vec4"}, {"roofColor", "vec4"}, {"edgeColor", "vec4"},
      {"edgeWidth", "number"}, {"strokeTexture", "number"}};
  return p;
}

CompileResult compile_feature_style(const json& features, const std::string& name) {
  CompileResult out;
  out.style.name = name;
  auto& errors = out.errors;
  if (!features.is_object()) {
    errors.push_back(at(name, "") + ": expected an object");
    return out;
  }
  // nlohmann::json objects iterate in key order; JS in insertion order. Error order
  // and meta order follow the key order in both (feature_style.js sorts the same way).
  std::vector<std::string> define_order;
  if (features.contains("defines") && features["defines"].is_object()) {
    for (const auto& [k, v] : features["defines"].items()) {
      NodePtr n = compile_value(v, at(name, "defines." + k), errors);
      if (n) {
        out.style.defines[k] = n;
        define_order.push_back(k);
      }
    }
  }
  std::map<std::string, int> state;  // 1 open, 2 done
  std::function<void(const std::string&, std::vector<std::string>)> visit = [&](const std::string& k,
                                                                                std::vector<std::string> path) {
    if (state[k] == 2) return;
    if (state[k] == 1) {
      std::string chain;
      for (const auto& p : path) chain += p + " → ";
      errors.push_back(at(name, "defines." + path.front()) + ": defines refer to themselves: " + chain + k);
      return;
    }
    state[k] = 1;
    std::set<std::string> refs;
    references(*out.style.defines[k], refs);
    path.push_back(k);
    for (const auto& r : refs)
      if (out.style.defines.count(r)) visit(r, path);
    state[k] = 2;
  };
  for (const auto& k : define_order)
    if (state[k] != 2) visit(k, {});
  for (const auto& [k, v] : features.items()) {
    if (k == "defines") continue;
    if (k == "meta") {
      if (!v.is_object()) {
        errors.push_back(at(name, "meta") + ": expected an object");
        continue;
      }
      for (const auto& [m, e] : v.items()) out.style.meta.emplace_back(m, compile_value(e, at(name, "meta." + m), errors));
      continue;
    }
    if (!feature_properties().count(k)) {
      errors.push_back(at(name, k) + ": unknown property");
      continue;
    }
    out.style.props.emplace_back(k, compile_property(v, at(name, k), errors));
  }
  return out;
}

FeatureValues evaluate_feature(const FeatureStyle& style, const PropertyFn& property) {
  FeatureValues out;
  std::map<std::string, Value> cache;
  Lookup lookup = [&](const std::string& n) -> Value {
    auto d = style.defines.find(n);
    if (d == style.defines.end()) {
      const json* p = property(n);
      return p ? from_property(*p) : Value::undefined();
    }
    if (auto c = cache.find(n); c != cache.end()) return c->second;
    EvalResult r = evaluate(*d->second, lookup);
    if (!r.error.empty()) throw EvalFailure{r.error};
    return cache[n] = r.value;
  };
  std::string where;
  auto run = [&](const Node& n) {
    EvalResult r = evaluate(n, lookup);
    if (!r.error.empty()) throw EvalFailure{r.error};
    return r.value;
  };
  try {
    for (const auto& [k, p] : style.props) {
      where = k;
      Value v;
      if (p.has_conditions) {
        for (size_t i = 0; i < p.conditions.size(); ++i) {
          where = k + ".conditions[" + std::to_string(i) + "][0]";
          const Value t = run(*p.conditions[i].first);
          if (t.kind != Value::Kind::Boolean) throw EvalFailure{"a condition must be a boolean, got " + type_name(t)};
          if (t.b) {
            where = k + ".conditions[" + std::to_string(i) + "][1]";
            v = run(*p.conditions[i].second);
            break;
          }
        }
      } else {
        v = run(*p.expr);
      }
      const std::string& want = feature_properties().at(k);
      if (v.kind != Value::Kind::Undefined && type_name(v) != want)
        throw EvalFailure{"must be a " + want + ", got " + type_name(v)};
      out.values[k] = v;
    }
    for (const auto& [m, e] : style.meta) {
      where = "meta." + m;
      out.meta[m] = run(*e);
    }
  } catch (const EvalFailure& f) {
    out.error = at(style.name, where) + ": " + f.reason;
  }
  return out;
}

}  // namespace merian::style
