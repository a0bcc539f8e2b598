// cpg_global refuses to start on a bad parameter: it exits non-zero, naming the parameter and value,
// and never advertises /fish/cpg_command.
#include <gtest/gtest.h>
#include <ros/package.h>
#include <ros/ros.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace {

struct Outcome {
  int exit_code = -1;
  std::string log;
};

// Runs the node under a time limit: a node that accepted its parameters would spin until killed
// (exit 124 from timeout).
Outcome runNode(const std::string& name, const std::string& args) {
  const std::string log = "/tmp/cpg_global_bad_" + name + "_" + std::to_string(::getpid()) + ".log";
  const std::string cmd = "timeout 15 rosrun asc_fish cpg_global __name:=" + name + " " + args + " > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  Outcome o;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream f(log);
  std::stringstream ss;
  ss << f.rdbuf();
  o.log = ss.str();
  std::remove(log.c_str());
  return o;
}

std::string handGait() { return ros::package::getPath("asc_fish") + "/config/cpg_hand_gait.yaml"; }

void expectRefused(const std::string& name, const std::string& args, const std::string& needle) {
  const Outcome o = runNode(name, args);
  EXPECT_NE(o.exit_code, 0) << o.log;
  EXPECT_NE(o.exit_code, 124) << "the node kept running with " << args;
  EXPECT_NE(o.log.find(needle), std::string::npos) << "log does not name '" << needle << "':\n" << o.log;
}

TEST(CpgGlobalBadParams, GoodParametersRunUntilStopped) {
  // The control: with good parameters the same command keeps running until timeout kills it.
  const std::string cmd = "timeout 3 rosrun asc_fish cpg_global __name:=cpg_good _params_file:=" + handGait() +
                          " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 124);
}

TEST(CpgGlobalBadParams, RefusesBadRateTriggerSigma) {
  const std::string file = " _params_file:=" + handGait();
  expectRefused("cpg_bad_rate", file + " _control_rate:=-5.0", "control_rate = -5");
  expectRefused("cpg_bad_trigger", file + " _trigger:=sometimes", "trigger = 'sometimes'");
  expectRefused("cpg_bad_sigma", file + " _exploration_sigma:=2.0", "exploration_sigma = 2");
  // A wrong type is refused too, never read as the default (it once ran at 50 Hz).
  expectRefused("cpg_rate_text", file + " _control_rate:=fast", "control_rate has the wrong type");
  expectRefused("cpg_seed_text", file + " _exploration_seed:=abc", "exploration_seed has the wrong type");
  expectRefused("cpg_bad_wait", file + " _file_wait:=-1.0", "file_wait = -1");
  // A double for an int is refused, not rounded (1.5 would have been seed 2).
  expectRefused("cpg_seed_double", file + " _exploration_seed:=1.5",
                "exploration_seed = 1.5 is a double where an integer is expected");
}

TEST(CpgGlobalBadParams, RefusesBadOrMissingCpgParameters) {
  const std::string path = "/tmp/cpg_global_bad_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << "amplitude: [0.2, 0.3, 0.4, 0.9]\nfrequency: [1, 1, 1, 1]\n"
                         "phase: [0, 0.8, 0.8, 0.8]\noffset: [0, 0, 0, 0]\n";
  expectRefused("cpg_bad_file", "_params_file:=" + path, "amplitude[3] (joint4) = 0.9");
  std::remove(path.c_str());
  expectRefused("cpg_missing_file", "_params_file:=/nonexistent/cpg.yaml", "/nonexistent/cpg.yaml");
  expectRefused("cpg_no_params", "", "~amplitude");
}

TEST(CpgGlobalBadParams, RefusesABadFamilyFile) {
  const std::string path = "/tmp/cpg_global_bad_family_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << "sets: []\n";
  expectRefused("cpg_family_empty", "_params_file:=" + path, "'sets' must be a non-empty list");
  const std::string cpg = "cpg: {amplitude: [0.2, 0.3, 0.4, 0.5], frequency: [1, 1, 1, 1], "
                          "phase: [0, 0.8, 0.8, 0.8], offset: [0, 0, 0, 0]}";
  std::ofstream(path) << "sets:\n  - {bearing_deg: 0, " << cpg << "}\n  - {bearing_deg: .nan, " << cpg << "}\n";
  expectRefused("cpg_family_nan", "_params_file:=" + path, "sets[1].bearing_deg is not finite");
  std::string inf = cpg;
  inf.replace(inf.find("offset: [0"), 10, "offset: [.inf");
  std::ofstream(path) << "sets:\n  - {bearing_deg: 0, " << inf << "}\n";
  expectRefused("cpg_family_inf", "_params_file:=" + path, "sets[0].cpg");
  std::remove(path.c_str());
}

TEST(CpgGlobalBadParams, RefusesABadPathFolder) {
  const std::string fixture = ros::package::getPath("asc_fish") + "/test/ros/path_fixture";
  expectRefused("cpg_path_and_file", "_path_dir:=" + fixture + " _params_file:=" + handGait(),
                "path_dir and ~params_file are both set");
  expectRefused("cpg_path_missing", "_path_dir:=/nonexistent/path", "has no segments.yaml");
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "cpg_global_bad_params_test");
  return RUN_ALL_TESTS();
}
