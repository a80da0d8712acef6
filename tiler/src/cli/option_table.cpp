// The table-independent halves of merian/option_table.h: number parsing,
// splitting a command line, laying out --help.
#include "merian/option_table.h"

#include <charconv>
#include <cmath>

namespace merian::cli {

std::string parse_number(const std::string& v, double lo, double hi, bool integral, double& out) {
  double x = 0;
  auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (v.empty() || ec != std::errc() || p != v.data() + v.size() || !std::isfinite(x) || (integral && x != std::floor(x)))
    return std::string(integral ? "expects an integer" : "expects a finite number") + ", got '" + v + "'";
  if (!(x >= lo && x <= hi)) {
    std::ostringstream s;
    s << "must be in [" << lo << ", " << hi << "], got " << v;
    return s.str();
  }
  out = x;
  return {};
}

Result<std::pair<std::vector<std::pair<std::size_t, std::string>>, std::vector<std::string>>> split_args(
    const std::vector<OptionName>& names, const std::vector<std::string>& args) {
  using R = Result<std::pair<std::vector<std::pair<std::size_t, std::string>>, std::vector<std::string>>>;
  std::pair<std::vector<std::pair<std::size_t, std::string>>, std::vector<std::string>> out;
  auto& [given, positional] = out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--") {
      positional.insert(positional.end(), args.begin() + static_cast<long>(i) + 1, args.end());
      break;
    }
    if (a.size() < 2 || a[0] != '-') {
      positional.push_back(a);
      continue;
    }
    std::string name, value;
    bool inline_value = false;
    std::size_t found = names.size();
    if (a[1] == '-') {
      name = a.substr(2);
      if (auto eq = name.find('='); eq != std::string::npos) value = name.substr(eq + 1), name.resize(eq), inline_value = true;
      for (std::size_t k = 0; k < names.size(); ++k)
        if (name == names[k].name) found = k;
    } else if (a.size() == 2) {
      for (std::size_t k = 0; k < names.size(); ++k)
        if (names[k].short_name && names[k].short_name == a[1]) found = k;
    }
    if (found == names.size()) return R::failure("unknown option " + a + " (see --help)");
    const OptionName& o = names[found];
    const std::string shown = std::string("--") + o.name;
    if (!o.arg) {
      if (inline_value) return R::failure("option " + shown + " takes no value");
      value = "true";
    } else if (!inline_value) {
      if (i + 1 >= args.size()) return R::failure("option " + shown + " needs a value " + o.arg);
      value = args[++i];
    }
    if (!o.repeatable)
      for (const auto& g : given)
        if (g.first == found) return R::failure("option " + shown + " given twice");
    given.emplace_back(found, std::move(value));
  }
  return R::success(std::move(out));
}

std::string help_rows(const std::vector<HelpRow>& rows) {
  std::string s, group;
  for (const auto& r : rows) {
    if (group != r.group) s += "\n" + (group = r.group) + ":\n";
    std::string left = "  " + r.left;
    if (left.size() < 32) left.resize(32, ' ');
    else left += "\n" + std::string(32, ' ');
    s += left + r.text + "\n";
  }
  return s;
}

std::string exit_codes_text(const std::vector<ExitCode>& codes) {
  auto what = [](ExitCode c) {
    switch (c) {
      case kExitOk: return "ok";
      case kExitArgs: return "bad command line";
      case kExitConfig: return "bad config file";
      case kExitPaths: return "missing directory";
      case kExitListen: return "cannot listen";
      case kExitRead: return "input unreadable";
      case kExitEncode: return "a tile could not be encoded";
      case kExitShardMismatch: return "merge: shards of other options, inputs or counts, or not one complete set";
      case kExitShardCorrupt: return "merge: a shard's output is incomplete or corrupt";
      case kExitWrite: return "output not writable";
      case kExitInspect: return "the tile does not decode";
      case kExitShrink: return "refused to replace the output with an empty or shrunken one";
      case kExitInterrupted: return "interrupted by a signal";
    }
    return "?";
  };
  std::string s = "Exit codes:";
  for (std::size_t i = 0; i < codes.size(); ++i)
    s += std::string(i ? "," : "") + " " + std::to_string(static_cast<int>(codes[i])) + " " + what(codes[i]);
  return s + ".\n";
}

}  // namespace merian::cli
