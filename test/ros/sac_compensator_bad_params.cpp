// Bad parameters stop sac_compensator before it subscribes, with an error naming the parameter and
// its value. The test starts the node itself (the rostest provides the master) and checks that it
// exits non-zero and says why.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <string>
#include <vector>

#include <ros/package.h>
#include <ros/ros.h>

#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/learning/compensator_observation.h"
#include "rostest_support.h"

namespace {

struct Outcome {
  int exit_code = -1;
  std::string output;
};

int run_count = 0;

// The name the next runNode() gives the node: a new one each run, since private parameters stay
// on the server after the node exits.
std::string nextNodeName() { return "bad_sac_compensator_" + std::to_string(run_count); }

// `timeout` ends a node that wrongly accepts the parameters (it would spin forever); "-s INT 3"
// ends one that is meant to keep running.
Outcome runNode(const std::string& args, const std::string& timeout = "20") {
  const std::string cmd = "timeout " + timeout + " rosrun asc_fish sac_compensator __name:=" + nextNodeName() +
                          " " + args + " 2>&1";
  ++run_count;
  Outcome o;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return o;
  char buf[512];
  while (fgets(buf, sizeof(buf), p) != nullptr) o.output += buf;
  const int status = pclose(p);
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

void expectRefused(const std::string& args, const std::string& expected) {
  const Outcome o = runNode(args);
  EXPECT_NE(o.exit_code, 0) << args << "\n" << o.output;
  EXPECT_NE(o.exit_code, 124) << args << ": the node kept running\n" << o.output;
  EXPECT_NE(o.output.find(expected), std::string::npos)
      << args << ": expected '" << expected << "' in\n" << o.output;
}

TEST(SacCompensatorBadParams, KlOutOfRange) {
  expectRefused("_k_l:=0.5", "k_l = 0.5 is invalid");
  expectRefused("_k_l:=-1.0", "k_l is refused: compensator config: action_scale = -1 is invalid");
}

TEST(SacCompensatorBadParams, PathFolder) {
  const std::string fixture = ros::package::getPath("asc_fish") + "/test/ros/path_fixture";
  expectRefused("_path_dir:=" + fixture + " _policy_file:=/tmp/x.bin", "give ~path_dir");
  expectRefused("_path_dir:=" + fixture + " _learning:=true", "do not learn");
  expectRefused("_path_dir:=/nonexistent/path", "has no segments.yaml");
}

TEST(SacCompensatorBadParams, OtherParameters) {
  expectRefused("_algorithm:=ppo", "algorithm is refused: compensator config: algorithm = 'ppo' is invalid");
  // A list cannot be given as a command-line parameter: set it on the server first.
  ros::param::set("/" + nextNodeName() + "/hidden_sizes", std::vector<int>{32, 0});
  expectRefused("", "hidden_sizes is refused: compensator config: hidden_sizes = 0 is invalid");
  ros::param::set("/" + nextNodeName() + "/hidden_sizes", std::string("wide"));
  expectRefused("", "hidden_sizes has the wrong type");
  expectRefused("_input_timeout:=0.0", "input_timeout = 0 is out of range");
  // A double for an int is refused, not rounded or truncated.
  expectRefused("_batch_size:=256.5", "batch_size = 256.5 is a double where an integer is expected");
  expectRefused("_seed:=1.0", "seed = 1.0 is a double where an integer is expected");
  XmlRpc::XmlRpcValue sizes;  // [32, 32.5]: an int, then a double
  sizes[0] = 32;
  sizes[1] = 32.5;
  ros::param::set("/" + nextNodeName() + "/hidden_sizes", sizes);
  expectRefused("", "hidden_sizes entry 1 = 32.5 is a double where an integer is expected");
  expectRefused("_k_l:=fast", "k_l has the wrong type");
  expectRefused("_initial_log_std:=-9.0", "initial_log_std is refused: compensator config: initial_log_std = -9 is invalid");
  expectRefused("_algorithm:=ddpg _initial_log_std:=-2.0", "initial_log_std is refused");
  expectRefused("_exploration_correlation:=1.0",
                "exploration_correlation is refused: compensator config: exploration_correlation = 1 is invalid (in [0, 1))");
  expectRefused("_observation:=pressure", "observation is refused: observation 'pressure' is not heading, course, steer or track");
  expectRefused("_policy_file:=/tmp/asc_fish_missing_policy.bin",
                "~policy_file = /tmp/asc_fish_missing_policy.bin cannot be loaded");
}

// A task-2 policy (action scale 0.1 rad) runs at its own scale unless ~k_l says otherwise: a user
// need not know the scale a training used, and a given ~k_l is still a check.
TEST(SacCompensatorBadParams, WithoutKlAPolicyRunsAtItsOwnScaleAndAGivenKlIsACheck) {
  asc_fish::CompensatorConfig c;
  c.observation = "track";
  c.obs_dim = asc_fish::observationDim(c.observation);
  c.act_dim = 4;
  c.action_scale = 0.1;
  const std::string path = "/tmp/asc_fish_sac_bad_params_k01.bin";
  asc_fish::makeCompensator(c)->save(path);
  const Outcome own = runNode("_policy_file:=" + path, "-s INT 3");
  EXPECT_EQ(own.output.find("FATAL"), std::string::npos) << own.output;
  EXPECT_NE(own.output.find("k_l 0.1000"), std::string::npos) << own.output;
  expectRefused("_policy_file:=" + path + " _k_l:=0.02", "was trained with action scale 0.1; this compensator uses 0.02");
  // The node's bound holds for a file's scale too.
  c.action_scale = 0.3;
  const std::string wide = "/tmp/asc_fish_sac_bad_params_k03.bin";
  asc_fish::makeCompensator(c)->save(wide);
  expectRefused("_policy_file:=" + wide, "its action scale 0.3 rad is beyond the node's (0, 0.1] rad");
}

TEST(SacCompensatorBadParams, GoodParametersKeepItRunning) {
  // The control case: with valid parameters the node is still up when timeout stops it.
  const Outcome o = runNode("_k_l:=0.03", "-s INT 3");
  EXPECT_EQ(o.output.find("FATAL"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("k_l 0.0300"), std::string::npos) << o.output;
}

}  // namespace

int main(int argc, char** argv) { return asc_fish::test::rostestMain(argc, argv, "sac_compensator_bad_params_test"); }
