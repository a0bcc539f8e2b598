// simulate_fish_bag: swims a model on a gait and writes the bag a real fish would leave
// (/fish/servo_command, /fish/odom, /fish/joint_states), for the system-identification demo and
// tests. --hidden swims the hidden fish of core/synthetic_fish.h instead of the model itself.
// usage: simulate_fish_bag --help.
#include <ros/time.h>

#include <iostream>
#include <string>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/sim/sim_recording.h"
#include "asc_fish/core/sysid/synthetic_fish.h"
#include "asc_fish/core/util/tool_args.h"
#include "asc_fish/ros/bag_recording.h"

using namespace asc_fish;

namespace {

const char* kUsage =
    "usage: simulate_fish_bag --out BAG [--model PATH] [--hidden] [--gait hand|fast|unseen] [--seconds T]\n"
    "                         [--delay TICKS] [--outlier-every N]\n"
    "Swims a model on a gait and writes the bag a real fish would leave (servo commands, tracked poses,\n"
    "joint states).\n"
    "  --out BAG          the bag to write (required)\n"
    "  --model PATH       the model (default: the shipped models/fish.xml)\n"
    "  --hidden           swim the hidden fish of the system-identification proof instead\n"
    "  --gait G           hand (default), fast or unseen\n"
    "  --seconds T        length (default 20 s)\n"
    "  --delay TICKS      command delay in control ticks (default 0)\n"
    "  --outlier-every N  every N-th tracked pose 0.5 m off (default 0: none)\n";

}  // namespace

int main(int argc, char** argv) {
  ros::Time::init();
  std::string model = defaultModelPath(), out, gait_name = "hand";
  bool hidden = false;
  double seconds = 20.0;
  long delay = 0, outlier_every = 0;
  ToolArgs args("simulate_fish_bag", kUsage);
  args.texts({{"--out", &out}, {"--model", &model}, {"--gait", &gait_name}});
  args.switches({{"--hidden", &hidden}});
  args.numbers({{"--seconds", &seconds, 0.1, 3600.0}});
  args.integers({{"--delay", &delay, 0, 100}, {"--outlier-every", &outlier_every, 0}});
  args.parse(argc, argv);
  if (out.empty()) args.fail("--out BAG is required");
  if (gait_name != "hand" && gait_name != "fast" && gait_name != "unseen")
    args.fail("--gait must be hand, fast or unseen, got '" + gait_name + "'");
  try {
    const auto gaits = fitGaits();
    NamedGait gait;
    if (gait_name == "hand") gait = gaits[0];
    else if (gait_name == "fast") gait = gaits[1];
    else gait = unseenGait();
    FishSim nominal(model);
    FishSim sim(nominal);
    if (hidden) applyWorldParams(hiddenFish(worldParamsOf(*nominal.model())), *nominal.model(), sim.mutableModel());
    Recording rec = simulateRecording(&sim, gait.gait, seconds, gait.name, static_cast<int>(delay));
    if (outlier_every > 0) {
      // A tracker losing the fish for a frame: half a metre off.
      for (std::size_t i = 5; i < rec.poses.size(); i += static_cast<std::size_t>(outlier_every)) rec.poses[i].pose.x += 0.5;
    }
    writeBagRecording(rec, out, BagTopics{});
    std::cout << "wrote " << out << ": " << gait.name << (hidden ? " on the hidden fish" : "") << ", " << seconds
              << " s, " << rec.commands.size() << " commands, " << rec.poses.size() << " poses\n";
  } catch (const std::exception& e) {
    std::cerr << "simulate_fish_bag: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
