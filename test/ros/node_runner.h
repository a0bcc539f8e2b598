#pragma once
// Runs a node of this package as a child process with a given name (its private parameters set
// beforehand on the parameter server) and reports how it ended and what it printed. Used to prove
// that a node refuses a bad parameter at start.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <array>
#include <functional>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace asc_fish {
namespace test {

struct NodeRun {
  int exit_code = -1;  // -1: still running at the time limit
  std::string output;
};

inline NodeRun runNode(const std::string& type, const std::string& name, int seconds = 20) {
  // SIGINT at the time limit lets a running node shut down and flush what it printed.
  const std::string cmd = "timeout -s INT -k 5 " + std::to_string(seconds) + " rosrun asc_fish " + type +
                          " __name:=" + name + " 2>&1";
  NodeRun run;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return run;
  std::array<char, 512> buf;
  while (fgets(buf.data(), buf.size(), pipe)) run.output += buf.data();
  const int status = pclose(pipe);
  // timeout(1) exits 124 when it had to stop the node, 137 when it had to kill it.
  if (WIFEXITED(status) && WEXITSTATUS(status) != 124 && WEXITSTATUS(status) != 137) {
    run.exit_code = WEXITSTATUS(status);
  }
  return run;
}

// The control case of a bad-parameter test: the node, with the parameters set for `name`, comes up
// (still running when stopped after 4 s) and prints `shown`; returns the run for further checks.
inline NodeRun expectStarts(const std::string& type, const std::string& name, const std::string& shown) {
  const NodeRun run = runNode(type, name, 4);
  EXPECT_EQ(run.exit_code, -1) << run.output;
  EXPECT_NE(run.output.find(shown), std::string::npos) << run.output;
  return run;
}

// Sets one private parameter of a fresh node name, runs the node, and expects it to exit with 1
// printing `shown` (the parameter and its value), before `started` (its start-up line) appears.
template <typename T>
void expectRefused(const std::string& type, const std::string& started, const std::string& name,
                   const std::string& param, const T& value, const std::string& shown) {
  ros::param::set("/" + name + "/" + param, value);
  const NodeRun run = runNode(type, name);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find(param), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(shown), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find(started), std::string::npos) << "it started: " << run.output;
}

// expectRefused for one node type: `const Refusals expectRefused{"servo_mux", "trigger cpg"};` and
// each test calls expectRefused(name, param, value, shown).
struct Refusals {
  std::string type, started;
  template <typename T>
  void operator()(const std::string& name, const std::string& param, const T& value,
                  const std::string& shown) const {
    expectRefused(type, started, name, param, value, shown);
  }
};

// Spins the global queue until `done` or the wall-clock time runs out.
inline bool spinUntil(const std::function<bool()>& done, double seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::ok() && ros::WallTime::now() < end) {
    ros::spinOnce();
    if (done()) return true;
    ros::WallDuration(0.001).sleep();
  }
  return done();
}

}  // namespace test
}  // namespace asc_fish
