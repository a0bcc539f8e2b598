// ToolArgs: the tools' flags and values, and the refusals that name them (exit status 2).
#include "asc_fish/core/util/tool_args.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

using namespace asc_fish;

namespace {

const char* kUsage = "usage: tool --name S --count N\n";

struct Parsed {
  std::string name;
  long count = -1;
  double gain = -1.0;
  std::pair<double, double> range{0.0, 0.0};
  bool quiet = false;
};

// The table a tool declares, read from `words` (argv[0] is the tool).
Parsed parse(std::vector<const char*> words, bool skip_ros_remappings = false) {
  words.insert(words.begin(), "tool");
  Parsed p;
  ToolArgs args("tool", kUsage);
  if (skip_ros_remappings) args.skipRosRemappings();
  args.texts({{"--name", &p.name}});
  args.integers({{"--count", &p.count, 1, 64}});
  args.numbers({{"--gain", &p.gain, 0.0}});
  args.ranges({{"--range", &p.range}});
  args.switches({{"--quiet", &p.quiet}});
  args.parse(static_cast<int>(words.size()), words.data());
  return p;
}

// The refusal of `words`: exit status 2, "tool: <why>" then the usage on stderr.
void expectRefused(std::vector<const char*> words, const std::string& why) {
  EXPECT_EXIT(parse(words), ::testing::ExitedWithCode(2), "tool: " + why + "\nusage: tool") << why;
}

}  // namespace

TEST(ToolArgs, ReadsFlagsAndTheirValuesInAnyOrder) {
  const Parsed p = parse({"--quiet", "--count", "7", "--name", "a b", "--gain", "0.25", "--range", "-1.5,2"});
  EXPECT_EQ(p.name, "a b");
  EXPECT_EQ(p.count, 7);
  EXPECT_DOUBLE_EQ(p.gain, 0.25);
  EXPECT_DOUBLE_EQ(p.range.first, -1.5);
  EXPECT_DOUBLE_EQ(p.range.second, 2.0);
  EXPECT_TRUE(p.quiet);
  const Parsed none = parse({});
  EXPECT_EQ(none.count, -1);
  EXPECT_FALSE(none.quiet);
}

TEST(ToolArgs, AValueMayLookLikeAFlagAndALaterFlagOverrides) {
  EXPECT_EQ(parse({"--name", "--quiet"}).name, "--quiet");
  EXPECT_FALSE(parse({"--name", "--quiet"}).quiet);
  EXPECT_EQ(parse({"--count", "2", "--count", "3"}).count, 3);
}

TEST(ToolArgsDeathTest, RoslaunchsOwnArgumentsArePassedOverOnlyWhenTheToolOptsIn) {
  const Parsed p = parse({"__name:=train_family", "--count", "4", "__log:=/tmp/x.log", "--name", "__a:=b"}, true);
  EXPECT_EQ(p.count, 4);
  EXPECT_EQ(p.name, "__a:=b");  // a flag's value stays its value
  EXPECT_EXIT(parse({"__name:=train_family"}), ::testing::ExitedWithCode(2), "unknown argument '__name:=train_family'");
  EXPECT_EXIT(parse({"__name"}, true), ::testing::ExitedWithCode(2), "unknown argument '__name'");
}

TEST(ToolArgsDeathTest, AToolsOwnCheckIsRefusedTheSameWay) {
  ToolArgs args("tool", kUsage);
  EXPECT_EXIT(args.fail("--name is required"), ::testing::ExitedWithCode(2), "tool: --name is required\nusage: tool");
}

TEST(ToolArgsDeathTest, BadArgumentsAreRefusedNamingTheFlagAndValue) {
  expectRefused({"--name"}, "--name needs a value");
  expectRefused({"--quiet", "--count"}, "--count needs a value");
  for (const std::string v : {"x", "7x", "0", "65", "99999999999999999999"}) {
    expectRefused({"--count", v.c_str()}, "--count needs a whole number in \\[1, 64\\], got '" + v + "'");
  }
  for (const std::string v : {"-1", "abc", "inf", "nan", ""}) {
    expectRefused({"--gain", v.c_str()}, "--gain needs a number >= 0, got '" + v + "'");
  }
  for (const std::string v : {"1", "1,x", "2,1", ","}) {
    expectRefused({"--range", v.c_str()}, "--range needs two numbers MIN,MAX \\(MIN <= MAX\\), got '" + v + "'");
  }
  for (const char* unknown : {"--bogus", "extra", "-x"}) {
    expectRefused({"--count", "3", unknown, "1"}, std::string("unknown argument '") + unknown + "'");
  }
}

TEST(ToolArgsDeathTest, HelpPrintsTheUsageOnStdoutAndSucceeds) {
  // Nothing on stderr: the usage goes to stdout, where a user pipes it into a pager.
  EXPECT_EXIT(parse({"--count", "3", "--help"}), ::testing::ExitedWithCode(0), "^$");
  EXPECT_EXIT(parse({"-h"}), ::testing::ExitedWithCode(0), "^$");
}

TEST(ToolArgs, SplitListDropsEmptyItems) {
  EXPECT_EQ(splitList("a,b,,c,"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(splitList("5"), (std::vector<std::string>{"5"}));
  EXPECT_TRUE(splitList("").empty());
}

TEST(ToolArgs, AListFlagKeepsEveryValueAndPositionalsAreCollectedWhereATakesThem) {
  std::vector<std::string> validate, bags;
  std::string out;
  ToolArgs args("tool", kUsage);
  args.texts({{"--out", &out}});
  args.lists({{"--validate", &validate}});
  args.positionals(&bags);
  const char* words[] = {"tool", "a.bag", "--validate", "c.bag", "--out", "f.xml", "b.bag", "--validate", "d.bag"};
  std::ostringstream o, e;
  EXPECT_EQ(args.parse(9, words, o, e), -1) << e.str();
  EXPECT_EQ(validate, (std::vector<std::string>{"c.bag", "d.bag"}));
  EXPECT_EQ(bags, (std::vector<std::string>{"a.bag", "b.bag"}));
  EXPECT_EQ(out, "f.xml");
}

TEST(ToolArgs, AToolThatReturnsItsStatusGetsTheRefusalOnItsStream) {
  std::vector<std::string> bags;
  long evals = 0;
  ToolArgs args("tool", kUsage);
  args.integers({{"--max-evals", &evals, 1}});
  args.positionals(&bags);
  auto status = [&](std::vector<const char*> words, std::string* out, std::string* err) {
    words.insert(words.begin(), "tool");
    std::ostringstream o, e;
    const int s = args.parse(static_cast<int>(words.size()), words.data(), o, e);
    *out = o.str();
    *err = e.str();
    return s;
  };
  std::string out, err;
  EXPECT_EQ(status({"--max-evals", "ten", "a.bag"}, &out, &err), 2);
  EXPECT_EQ(err, std::string("tool: --max-evals needs a whole number >= 1, got 'ten'\n") + kUsage);
  EXPECT_EQ(status({"--bogus", "1"}, &out, &err), 2);
  EXPECT_NE(err.find("unknown argument '--bogus'"), std::string::npos) << err;
  EXPECT_EQ(status({"--max-evals"}, &out, &err), 2);
  EXPECT_NE(err.find("--max-evals needs a value"), std::string::npos) << err;
  EXPECT_EQ(status({"--help"}, &out, &err), 0);
  EXPECT_EQ(out, kUsage);
  EXPECT_TRUE(err.empty());
  std::ostringstream e;
  EXPECT_EQ(args.fail("no recordings given", e), 2);
  EXPECT_EQ(e.str(), std::string("tool: no recordings given\n") + kUsage);
}
