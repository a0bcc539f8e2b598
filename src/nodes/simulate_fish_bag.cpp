// simulate_fish_bag: swims a model on a gait and writes the bag a real fish would leave
// (/fish/servo_command, /fish/odom, /fish/joint_states), for the system-identification demo and
// tests. --hidden swims the hidden fish of core/synthetic_fish.h instead of the model itself.
// usage: simulate_fish_bag --out BAG [--model PATH] [--hidden] [--gait hand|fast|unseen]
//                          [--seconds T] [--delay TICKS] [--outlier-every N]
#include <ros/time.h>

#include <iostream>
#include <string>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/sim/sim_recording.h"
#include "asc_fish/core/sysid/synthetic_fish.h"
#include "asc_fish/ros/bag_recording.h"

using namespace asc_fish;

int main(int argc, char** argv) {
  ros::Time::init();
  std::string model = defaultModelPath(), out, gait_name = "hand";
  bool hidden = false;
  double seconds = 20.0;
  int delay = 0, outlier_every = 0;
  const char* usage =
      "usage: simulate_fish_bag --out BAG [--model PATH] [--hidden] [--gait hand|fast|unseen] [--seconds T] "
      "[--delay TICKS] [--outlier-every N]\n";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--hidden") {
      hidden = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::cerr << usage;
      return 2;
    }
    const std::string v = argv[++i];
    try {
      if (a == "--out") out = v;
      else if (a == "--model") model = v;
      else if (a == "--gait") gait_name = v;
      else if (a == "--seconds") seconds = std::stod(v);
      else if (a == "--delay") delay = std::stoi(v);
      else if (a == "--outlier-every") outlier_every = std::stoi(v);
      else {
        std::cerr << usage;
        return 2;
      }
    } catch (const std::logic_error&) {
      std::cerr << "simulate_fish_bag: " << a << ": '" << v << "' is not a number\n";
      return 2;
    }
  }
  if (out.empty()) {
    std::cerr << usage;
    return 2;
  }
  try {
    const auto gaits = fitGaits();
    NamedGait gait;
    if (gait_name == "hand") gait = gaits[0];
    else if (gait_name == "fast") gait = gaits[1];
    else if (gait_name == "unseen") gait = unseenGait();
    else throw std::invalid_argument("--gait must be hand, fast or unseen, got '" + gait_name + "'");
    FishSim nominal(model);
    FishSim sim(nominal);
    if (hidden) applyWorldParams(hiddenFish(worldParamsOf(*nominal.model())), *nominal.model(), sim.mutableModel());
    Recording rec = simulateRecording(&sim, gait.gait, seconds, gait.name, delay);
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
