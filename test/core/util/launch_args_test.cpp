#include "asc_fish/core/util/launch_args.h"

#include <gtest/gtest.h>

namespace asc_fish {
namespace {

const char* kLaunch = R"xml(<launch>
  <!-- <arg name="commented_out" default="1"/> -->
  <arg name="driver" default="sim" doc="sim | maestro"/>
  <arg
      name="results_dir" default="$(env HOME)/x"/>
  <arg name="driver_is_known" value="$(eval 1)"/>
  <node pkg="asc_fish" type="cpg_global" name="cpg_global"><param name="not_an_arg" value="1"/></node>
  <include file="$(find asc_fish)/launch/sim.launch">
    <arg name="mode" value="paced"/>
  </include>
  <include file="$(find asc_fish)/launch/empty.launch"/>
  <arg name="after_includes" default="1"/>
</launch>)xml";

TEST(LaunchArgs, DeclaredArgsSkipCommentsAndParams) {
  EXPECT_EQ(declaredLaunchArgs(kLaunch),
            (std::vector<std::string>{"driver", "results_dir", "driver_is_known", "after_includes"}));
}

TEST(LaunchArgs, SettableArgsHaveNoValue) {
  EXPECT_EQ(settableLaunchArgs(kLaunch), (std::vector<std::string>{"driver", "results_dir", "after_includes"}));
}

TEST(LaunchArgs, AMisspeltArgumentIsNamed) {
  const LaunchCall call = parseLaunchCall(
      {"/usr/bin/python3", "/usr/bin/roslaunch", "asc_fish", "run.launch", "driver:=maestro", "parms_file:=/x.yaml",
       "__ns:=fish_a", "_private:=1", "--screen"},
      "run.launch");
  ASSERT_TRUE(call.found);
  EXPECT_EQ(call.names, (std::vector<std::string>{"driver", "parms_file"}));
  EXPECT_EQ(call.values[1], "/x.yaml");
  EXPECT_EQ(unknownLaunchArgs(call, declaredLaunchArgs(kLaunch)), std::vector<std::string>{"parms_file"});
}

TEST(LaunchArgs, DeclaredArgumentsPass) {
  const LaunchCall call = parseLaunchCall({"roslaunch", "/ws/src/asc_fish/launch/run.launch", "results_dir:=/r"}, "run.launch");
  ASSERT_TRUE(call.found);
  EXPECT_TRUE(unknownLaunchArgs(call, declaredLaunchArgs(kLaunch)).empty());
}

TEST(LaunchArgs, AnIncludedFileIsNotTheCall) {
  // run.launch included from a user's own launch file: its arguments are checked by roslaunch.
  const LaunchCall call = parseLaunchCall({"roslaunch", "my_pkg", "my.launch", "whatever:=1"}, "run.launch");
  EXPECT_FALSE(call.found);
  EXPECT_TRUE(call.names.empty());
  // Nor does a file whose name merely ends the same way count.
  EXPECT_FALSE(parseLaunchCall({"roslaunch", "x", "myrun.launch"}, "run.launch").found);
}

TEST(LaunchArgs, TheRefusalNamesTheFirstUnknownArgumentAndItsNearestDeclaredOne) {
  const std::string declared = kLaunch;
  const LaunchCall typo = parseLaunchCall({"roslaunch", "asc_fish", "run.launch", "drver:=sim", "resuts_dir:=/r"}, "run.launch");
  const std::string why = launchCallRefusal(typo, "run.launch", declared, {}, "");
  EXPECT_NE(why.find("run.launch has no argument 'drver' (did you mean 'driver'?)"), std::string::npos) << why;
  // The arguments a command line may set: not driver_is_known (value=).
  EXPECT_NE(why.find("Its arguments: driver, results_dir, after_includes"), std::string::npos) << why;
  // Nothing near: no guess.
  const LaunchCall far = parseLaunchCall({"roslaunch", "asc_fish", "run.launch", "speed:=1"}, "run.launch");
  EXPECT_EQ(launchCallRefusal(far, "run.launch", declared, {}, "").find("did you mean"), std::string::npos);
}

TEST(LaunchArgs, RequireOneOfNeedsOneOfThemOnTheCommandLine) {
  const std::string declared = kLaunch;
  const std::vector<std::string> one_of{"results_dir", "after_includes"};
  const LaunchCall none = parseLaunchCall({"roslaunch", "run.launch", "driver:=maestro"}, "run.launch");
  EXPECT_EQ(launchCallRefusal(none, "run.launch", declared, one_of, "a real fish"),
            "run.launch: a real fish: give one of results_dir, after_includes explicitly");
  const LaunchCall one = parseLaunchCall({"roslaunch", "run.launch", "driver:=maestro", "after_includes:=2"}, "run.launch");
  EXPECT_EQ(launchCallRefusal(one, "run.launch", declared, one_of, "a real fish"), "");
  EXPECT_EQ(launchCallRefusal(none, "run.launch", declared, {}, ""), "");
  // An included file (not on the command line) is roslaunch's to check: never refused here.
  const LaunchCall included = parseLaunchCall({"roslaunch", "my.launch", "whatever:=1"}, "run.launch");
  EXPECT_EQ(launchCallRefusal(included, "run.launch", declared, one_of, ""), "");
}

}  // namespace
}  // namespace asc_fish
