#pragma once
// Runs a node of this package as a child process with a given name (its private parameters set
// beforehand on the parameter server) and reports how it ended and what it printed. Used to prove
// that a node refuses a bad parameter at start.
#include <ros/ros.h>

#include <array>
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

}  // namespace test
}  // namespace asc_fish
