// One option table per program, read by its command-line parser, by its
// config-file reader (merian-server) and by --help, so that they cannot drift
// (after tippecanoe, whose --help is printed from the table the parser reads).
// merian-tiler (tiler/src/cli/options.cpp) and merian-server
// (server/src/http/options.cpp) both use it.
#pragma once
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "merian/exit_codes.h"
#include "merian/result.h"

namespace merian::cli {

// Stores one value (as text) into `T`; returns why the value is bad, empty if
// it is good. Flags receive "true". `base` is the directory relative paths in
// the value are taken against: the working directory for the command line, the
// repository root for merian-server's config file.
template <class T>
using Setter = std::function<std::string(T&, const std::string& value, const std::filesystem::path& base)>;

template <class T>
struct Option {
  const char* group;       // --help section, in table order
  const char* name;        // long name without "--" (config key: '-' written '_')
  char short_name;         // 0: none
  const char* arg;         // the value's placeholder in --help; nullptr: a flag
  const char* help;
  Setter<T> set;
  std::function<std::string(const T&)> show = {};  // the default for --help; empty: none shown
  bool repeatable = false;  // may be given more than once (each adds a value)
  bool in_config = false;   // may also be set in a config file
};

// The one number parser of both programs: the whole text is a finite number in
// [lo, hi] and, if `integral`, a whole number. Returns why not, or "".
std::string parse_number(const std::string& text, double lo, double hi, bool integral, double& out);

// The field a chain of member pointers leads to: field(t, &A::b, &B::c) is t.b.c.
template <class F>
F& field(F& x) {
  return x;
}
template <class T, class M, class... Ms>
auto& field(T& x, M T::*m, Ms... ms) {
  return field(x.*m, ms...);
}
template <class T, class M, class... Ms>
const auto& field(const T& x, M T::*m, Ms... ms) {
  return field(x.*m, ms...);
}

// A numeric option stored at t.<path> (any arithmetic field type).
template <class T, class... Ms>
Setter<T> number(double lo, double hi, Ms... path) {
  return [=](T& t, const std::string& v, const std::filesystem::path&) {
    auto& out = field(t, path...);
    using F = std::remove_reference_t<decltype(out)>;
    static_assert(std::is_arithmetic_v<F>, "number() sets numeric fields");
    double x = 0;
    std::string err = parse_number(v, lo, hi, std::is_integral_v<F>, x);
    if (err.empty()) out = static_cast<F>(x);
    return err;
  };
}

// The value of a numeric or string field at t.<path>, for --help.
template <class T, class... Ms>
std::function<std::string(const T&)> shown(Ms... path) {
  return [=](const T& t) {
    std::ostringstream s;
    s << field(t, path...);
    return s.str();
  };
}

// A flag stored as a bool at t.<path>: "true" or "false".
template <class T, class... Ms>
Setter<T> flag(Ms... path) {
  return [=](T& t, const std::string& v, const std::filesystem::path&) -> std::string {
    if (v == "true") field(t, path...) = true;
    else if (v == "false") field(t, path...) = false;
    else return "expects true or false, got '" + v + "'";
    return {};
  };
}

// A command line split by the table: (option, value) in the order given, and
// the arguments that are not options (after "--", all of them).
template <class T>
struct CommandLine {
  std::vector<std::pair<const Option<T>*, std::string>> given;
  std::vector<std::string> positional;
};

// Table-independent parts of the split and of --help (option_table.cpp).
struct OptionName {
  const char* name;
  char short_name;
  const char* arg;
  bool repeatable;
};
// Index into `names` of each option given (value alongside), or an error.
Result<std::pair<std::vector<std::pair<std::size_t, std::string>>, std::vector<std::string>>> split_args(
    const std::vector<OptionName>& names, const std::vector<std::string>& args);
struct HelpRow {
  const char* group;
  std::string left;  // "-o, --output DIR"
  std::string text;  // help [default]
};
std::string help_rows(const std::vector<HelpRow>& rows);

// Splits `args` (without the program name): --name VALUE, --name=VALUE, -x VALUE,
// flags, "--". Unknown options, missing or unexpected values and options that
// are not repeatable but given twice are errors naming the option.
template <class T>
Result<CommandLine<T>> split_command_line(const std::vector<Option<T>>& table, const std::vector<std::string>& args) {
  std::vector<OptionName> names;
  for (const auto& o : table) names.push_back({o.name, o.short_name, o.arg, o.repeatable});
  auto r = split_args(names, args);
  if (!r.ok()) return Result<CommandLine<T>>::failure(r.errors.front());
  CommandLine<T> c;
  for (auto& [i, v] : r.value->first) c.given.emplace_back(&table[i], std::move(v));
  c.positional = std::move(r.value->second);
  return Result<CommandLine<T>>::success(std::move(c));
}

// Applies one (option, value) pair: "" or "--name: why".
template <class T>
std::string apply(const Option<T>& o, T& t, const std::string& value, const std::filesystem::path& base) {
  std::string err = o.set(t, value, base);
  return err.empty() ? err : "--" + std::string(o.name) + ": " + err;
}

// The options part of --help: one section per group, each option with its
// placeholder, help and (where `show` is set) its default from `defaults`.
template <class T>
std::string help_text(const std::vector<Option<T>>& table, const T& defaults) {
  bool any_short = false;
  for (const auto& o : table) any_short = any_short || o.short_name;
  std::vector<HelpRow> rows;
  for (const auto& o : table) {
    std::string left = o.short_name ? std::string("-") + o.short_name + ", " : any_short ? "    " : "";
    left += std::string("--") + o.name + (o.arg ? std::string(" ") + o.arg : "");
    std::string text = o.help;
    if (o.show) text += " [" + o.show(defaults) + "]";
    rows.push_back({o.group, std::move(left), std::move(text)});
  }
  return help_rows(rows);
}

// "Exit codes: 0 ok, 101 bad command line, ..." for the codes a program uses
// (exit_codes.h), for the end of its --help.
std::string exit_codes_text(const std::vector<ExitCode>& codes);

}  // namespace merian::cli
