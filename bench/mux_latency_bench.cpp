// Latency of servo_mux on loopback: a /fish/cpg_command in -> the /fish/servo_command with the same
// stamp out, through the running node (trigger cpg, wait_for_compensation false), ping-pong.
// Needs a ROS master and a servo_mux node (see docs/servo.md):
//   roscore &  rosrun asc_fish servo_mux _wait_for_compensation:=false &  rosrun asc_fish mux_latency_bench
// Reports p50/p99/max in microseconds as counters. Only the catkin build has ROS to link against.
#include <benchmark/benchmark.h>

#include <cstdio>

#ifdef ROS_PACKAGE_NAME
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <algorithm>
#include <atomic>
#include <vector>

#include "asc_fish/JointCommand.h"

namespace {

struct Loop {
  ros::NodeHandle nh;
  ros::CallbackQueue queue;
  ros::Publisher pub;
  ros::Subscriber sub;
  ros::Time awaited;
  bool arrived = false;

  Loop() {
    nh.setCallbackQueue(&queue);
    pub = nh.advertise<asc_fish::JointCommand>("fish/cpg_command", 10);
    sub = nh.subscribe<asc_fish::JointCommand>(
        "fish/servo_command", 10,
        [this](const asc_fish::JointCommand::ConstPtr& m) { arrived = arrived || m->header.stamp == awaited; },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  bool connected() const { return pub.getNumSubscribers() > 0 && sub.getNumPublishers() > 0; }
};

void BM_CpgToServoCommand(benchmark::State& state) {
  static Loop loop;
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(10.0);
  while (!loop.connected() && ros::WallTime::now() < give_up) ros::WallDuration(0.01).sleep();
  if (!loop.connected()) {
    state.SkipWithError("no servo_mux on fish/cpg_command -> fish/servo_command");
    return;
  }
  asc_fish::JointCommand m;
  m.name = {"joint1", "joint2", "joint3", "joint4"};
  m.position = {0.1, 0.2, 0.3, 0.4};
  std::vector<double> us;
  us.reserve(state.max_iterations);
  for (auto _ : state) {
    m.header.stamp = ros::Time::now();
    loop.awaited = m.header.stamp;
    loop.arrived = false;
    const ros::WallTime sent = ros::WallTime::now();
    loop.pub.publish(m);
    while (!loop.arrived && (ros::WallTime::now() - sent).toSec() < 1.0) {
      loop.queue.callAvailable(ros::WallDuration(0.001));
    }
    const double dt = (ros::WallTime::now() - sent).toSec();
    if (!loop.arrived) {
      state.SkipWithError("a servo command did not come back within 1 s");
      return;
    }
    us.push_back(dt * 1e6);
    state.SetIterationTime(dt);
  }
  std::sort(us.begin(), us.end());
  const auto pct = [&us](double p) { return us[std::min(us.size() - 1, static_cast<size_t>(p * us.size()))]; };
  state.counters["p50_us"] = pct(0.50);
  state.counters["p99_us"] = pct(0.99);
  state.counters["max_us"] = us.back();
}
BENCHMARK(BM_CpgToServoCommand)->Iterations(5000)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "mux_latency_bench", ros::init_options::AnonymousName);
  if (!ros::master::check()) {
    std::fprintf(stderr, "mux_latency_bench: no ROS master. Start roscore and servo_mux first:\n"
                         "  roscore & rosrun asc_fish servo_mux _wait_for_compensation:=false &\n");
    return 1;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

#else  // core-only build: nothing to measure without ROS

int main() {
  std::fprintf(stderr, "mux_latency_bench needs the catkin build (it talks to a servo_mux node)\n");
  return 1;
}

#endif
