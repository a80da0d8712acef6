// merian/option_table.h, the option table both merian-tiler and merian-server
// parse and print --help from: splitting, the one number parser, defaults in
// --help read from the options struct, exit-code lines.
#include <gtest/gtest.h>

#include "merian/option_table.h"

using namespace merian;

namespace {

struct Opts {
  int n = 7;
  double x = 0.25;
  bool verbose = false;
  std::vector<std::string> names;
  std::string out;
};

const std::vector<cli::Option<Opts>>& table() {
  static const std::vector<cli::Option<Opts>> t = {
      {"Numbers", "count", 'n', "N", "how many", cli::number<Opts>(0, 10, &Opts::n), cli::shown<Opts>(&Opts::n)},
      {"Numbers", "ratio", 0, "F", "a part", cli::number<Opts>(0, 1, &Opts::x), cli::shown<Opts>(&Opts::x)},
      {"Other", "verbose", 'v', nullptr, "talk", cli::flag<Opts>(&Opts::verbose)},
      {"Other", "name", 0, "S", "repeatable",
       [](Opts& o, const std::string& v, const std::filesystem::path&) { o.names.push_back(v); return std::string(); }, {},
       true},
      {"Other", "an-option-with-a-long-name", 'o', "DIR", "long left column",
       [](Opts& o, const std::string& v, const std::filesystem::path&) { o.out = v; return std::string(); }},
  };
  return t;
}

Result<Opts> parse(const std::vector<std::string>& args) {
  auto cl = cli::split_command_line(table(), args);
  if (!cl.ok()) return Result<Opts>::failure(cl.errors.front());
  Opts o;
  for (const auto& [opt, v] : cl.value->given)
    if (auto err = cli::apply(*opt, o, v, {}); !err.empty()) return Result<Opts>::failure(err);
  o.names.insert(o.names.end(), cl.value->positional.begin(), cl.value->positional.end());
  return Result<Opts>::success(o);
}

}  // namespace

TEST(OptionTable, SplitsEveryForm) {
  auto r = parse({"-n", "3", "--ratio=0.5", "-v", "--name", "a", "--name=b", "pos", "--", "--count"});
  ASSERT_TRUE(r.ok()) << r.errors.front();
  EXPECT_EQ(r.value->n, 3);
  EXPECT_DOUBLE_EQ(r.value->x, 0.5);
  EXPECT_TRUE(r.value->verbose);
  EXPECT_EQ(r.value->names, (std::vector<std::string>{"a", "b", "pos", "--count"}));
}

TEST(OptionTable, ErrorsNameTheOptionAndTheReason) {
  struct Case {
    std::vector<std::string> args;
    const char* needle;
  };
  for (const auto& c : std::vector<Case>{{{"--bogus"}, "unknown option --bogus"},
                                         {{"-x"}, "unknown option -x"},
                                         {{"--count"}, "--count needs a value N"},
                                         {{"--verbose=yes"}, "--verbose takes no value"},
                                         {{"-n", "1", "--count", "2"}, "--count given twice"},
                                         {{"--count", "2.5"}, "--count: expects an integer, got '2.5'"},
                                         {{"--count", "11"}, "--count: must be in [0, 10], got 11"},
                                         {{"--ratio", "0.5x"}, "--ratio: expects a finite number, got '0.5x'"},
                                         {{"--ratio", "nan"}, "--ratio: expects a finite number"},
                                         {{"--ratio", ""}, "--ratio: expects a finite number"}}) {
    auto r = parse(c.args);
    ASSERT_FALSE(r.ok()) << c.args.front();
    EXPECT_NE(r.errors.front().find(c.needle), std::string::npos) << r.errors.front();
  }
}

TEST(OptionTable, NumberParserAcceptsExponentsForWholeNumbers) {
  double v = 0;
  EXPECT_EQ(cli::parse_number("1e1", 0, 30, true, v), "");
  EXPECT_EQ(v, 10);
  EXPECT_NE(cli::parse_number("1e400", 0, 1e300, false, v), "");
}

TEST(OptionTable, HelpComesFromTheTableWithDefaultsFromTheStruct) {
  Opts d;
  d.n = 4;  // the default shown is the struct's, not a string in the table
  const std::string h = cli::help_text(table(), d);
  EXPECT_NE(h.find("\nNumbers:\n"), std::string::npos) << h;
  EXPECT_NE(h.find("  -n, --count N"), std::string::npos) << h;
  EXPECT_NE(h.find("how many [4]"), std::string::npos) << h;
  EXPECT_NE(h.find("      --ratio F"), std::string::npos) << h;  // aligned under the short names
  EXPECT_NE(h.find("a part [0.25]"), std::string::npos) << h;
  EXPECT_NE(h.find("talk\n"), std::string::npos) << h;  // no default shown for a flag
  // a left column too wide for 32 characters puts the text on the next line
  EXPECT_NE(h.find("--an-option-with-a-long-name DIR\n" + std::string(32, ' ') + "long left column"), std::string::npos) << h;
  EXPECT_LT(h.find("Numbers:"), h.find("Other:"));
}

TEST(OptionTable, ExitCodesText) {
  EXPECT_EQ(cli::exit_codes_text({kExitOk, kExitArgs, kExitRead}), "Exit codes: 0 ok, 101 bad command line, 105 input unreadable.\n");
}
