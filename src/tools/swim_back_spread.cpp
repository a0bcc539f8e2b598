// swim_back_spread: how much a fish that resets itself (core SwimBack) spreads one controller's
// score, against exact starts, with and without the task framed from the actual start
// (docs/trainer.md, "Resets on a real fish"). ROS-free: the episodes and the return legs are chained
// in one simulator with the tank's walls, as on a real fish.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "asc_fish/core/cpg/hopf_cpg.h"
#include "asc_fish/core/episode/policy_compensation.h"
#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/episode/swim_back.h"
#include "asc_fish/core/episode/swim_back_rollout.h"
#include "asc_fish/core/episode/tank_walls.h"
#include "asc_fish/core/training/path_controller.h"
#include "asc_fish/core/util/format.h"
#include "asc_fish/core/util/spread.h"
#include "asc_fish/core/util/tool_args.h"

namespace fs = std::filesystem;
using namespace asc_fish;

namespace {

const char* kUsage =
    "usage: swim_back_spread --results DIR [--task FILE] [--model PATH] [--tank 'x0 x1 y0 y1'] [--starts N]\n"
    "                        [--wall-margin M] [--start-tolerance M] [--csv FILE] [--notes] [--tracker]\n"
    "                        [--tracker-seed N] [--return-gait FILE] [--episode-tracker]\n"
    "Runs DIR's controller (cpg_params.yaml, and policy.bin when summary.json says the final uses it) on\n"
    "the task N times from the exact start, then N times each after the core swim back from where the\n"
    "last episode ended (in one simulator with the tank's walls), once as given and once with the task\n"
    "framed from the actual start, and prints the spread (median [min, max]) of score, J/m and final\n"
    "deviation, and the return legs' time and energy. Defaults: config/task1.yaml, models/fish.xml,\n"
    "the rehearsal tank -1.5 5.5 -2 4, 20 starts, wall margin 0.2 m, the trainer's start tolerance 0.3 m\n"
    "(the swim back aims inside it as the trainer's does). A failed attempt is named on stderr;\n"
    "--notes names every step of every return (glide, turn, approach). --tracker: the swim back sees the\n"
    "fish as in the rehearsal tank (tank.launch's motion capture: 25 Hz, 3 mm and 0.02 rad of noise, 30 ms\n"
    "latency, 2 % of samples starting a 0.2 s dropout; tracker_odom's estimate), held while it is lost;\n"
    "--tracker-seed seeds its draws (default 1, one sequence per leg). --return-gait: the CPG parameters\n"
    "the swim back swims with (the trainer's ~swim_back_gait; default DIR's). --episode-tracker: the\n"
    "episodes too are steered on what the tank's tracker sees (Rollout::Options::tracking; each episode's\n"
    "draws seeded from --tracker-seed), as in the rehearsal tank; their metrics are of the truth.\n";

struct Row {
  std::string kind;
  int index = 0;
  Pose2D start;
  EpisodeMetrics m;
  double leg_time = 0.0, leg_energy = 0.0;
  int attempts = 0;
  bool framed = false;
};

struct Controller {
  CpgParams params;
  std::unique_ptr<Compensator> policy;
};

// Set by --episode-tracker: each episode steered on the tank tracker's estimate, seeded anew.
std::optional<EpisodeTracking> g_episode_tracking;
std::uint64_t g_episode_seed = 0;

RolloutResult runEpisode(const FishSim& sim, const TaskSpec& task, Controller& c, const RolloutStart* from) {
  ServoMuxConfig mux;
  if (c.policy) mux.compensation_limit = std::max(mux.compensation_limit, c.policy->actionScale());
  Rollout rollout(sim, task, HopfCpg::Options{}, mux);
  Rollout::Options o;
  o.compensator = actingOnMean(c.policy.get());
  o.start = from;
  o.capture_end = true;
  if (g_episode_tracking) {
    g_episode_tracking->emulator.seed = ++g_episode_seed;
    o.tracking = &*g_episode_tracking;
  }
  return rollout.run(c.params, o);
}

void printSpread(const char* label, const std::vector<Row>& rows) {
  std::vector<double> score, jpm, dev;
  int ok = 0;
  for (const Row& r : rows) {
    score.push_back(r.m.score);
    jpm.push_back(r.m.energy_per_m);
    dev.push_back(r.m.deviation_pct);
    ok += r.m.success ? 1 : 0;
  }
  std::printf("%-22s n %2zu  reached %2d  score %s  J/m %s  deviation %% %s\n", label, rows.size(), ok,
              formatSpread(spreadOf(score), "%.4f").c_str(), formatSpread(spreadOf(jpm), "%.3f").c_str(),
              formatSpread(spreadOf(dev), "%.2f").c_str());
}

}  // namespace

int main(int argc, char** argv) {
  std::string results, task_path = std::string(ASC_FISH_SOURCE_DIR) + "/config/task1.yaml", model = defaultModelPath();
  std::string tank_text = "-1.5 5.5 -2 4", csv, return_gait;
  long starts = 20, tracker_seed = 1;
  double margin = 0.2, start_tolerance = 0.3;
  ToolArgs args("swim_back_spread", kUsage);
  args.texts({{"--results", &results}, {"--task", &task_path}, {"--model", &model}, {"--tank", &tank_text}, {"--csv", &csv}, {"--return-gait", &return_gait}});
  args.integers({{"--starts", &starts, 1, 1000}, {"--tracker-seed", &tracker_seed, 0, 1000000}});
  args.numbers({{"--wall-margin", &margin, 0.0, 10.0}, {"--start-tolerance", &start_tolerance, 1e-6, 100.0}});
  bool notes = false, tracked = false, episode_tracked = false;
  args.switches({{"--notes", &notes}, {"--tracker", &tracked}, {"--episode-tracker", &episode_tracked}});
  args.parse(argc, argv);
  if (episode_tracked) {
    g_episode_tracking.emplace();
    g_episode_seed = static_cast<std::uint64_t>(tracker_seed) * 1000003u;
  }
  if (results.empty()) args.fail("--results DIR is required");
  try {
    const TaskSpec task = loadTaskSpec(task_path);
    const TankWalls tank = parseTankWalls(tank_text, "--tank");
    const std::string fit = tank.whyTaskDoesNotFit(task, margin);
    if (!fit.empty()) args.fail("--tank " + tank_text + " does not hold the task: " + fit);
    const SegmentController sc = segmentControllerFromResults(results, task.targets.back());
    Controller c;
    c.params = sc.params;
    if (!sc.policy_file.empty()) c.policy = loadPolicyCompensator(sc.policy_file);
    const CpgParams swim_back_gait = return_gait.empty() ? c.params : loadCpgParams(return_gait);
    FishSimOptions options;
    options.walls = tank;
    FishSim sim(model, options);

    std::vector<Row> exact, back[3];
    RolloutResult first;
    for (int i = 0; i < starts; ++i) {
      RolloutResult r = runEpisode(sim, task, c, nullptr);
      exact.push_back(Row{"exact", i, task.start, r.metrics});
      if (i == 0) first = std::move(r);
    }
    std::vector<double> leg_time, leg_energy, episode_time, episode_energy, attempts;
    int operator_calls = 0, unframable = 0;
    double held_s = 0.0;
    // 0: as given; 1: framed; 2: framed, and the CPG restarted from rest at the episode's start (as a
    // simulator reset restarts it) instead of running on from the return leg.
    for (int variant = 0; variant < 3; ++variant) {
      const bool framed = variant > 0;
      std::shared_ptr<const RolloutStart> end = first.end;
      // One controller for the whole run, as the trainer keeps it: what it learns of the fish's coasting carries on.
      SwimBack controller(SwimBackConfig::forStartTolerance(start_tolerance), swim_back_gait, task.start, tank);
      for (int i = 0; i < starts; ++i) {
        std::optional<SwimBackTracking> tracking;
        if (tracked) {
          tracking.emplace();
          tracking->emulator.seed = static_cast<std::uint64_t>(tracker_seed) * 100003u + variant * 1000u + i;
        }
        const SwimBackLeg leg = runSwimBack(sim, *end, controller, 600.0, false, tracking);
        held_s += leg.held_s;
        for (const std::string& n : leg.notes) {
          if (notes || n.find("failed") != std::string::npos) std::fprintf(stderr, "start %d: %s\n", i, n.c_str());
        }
        Row row;
        row.kind = variant == 0 ? "swim_back" : variant == 1 ? "swim_back_framed" : "swim_back_framed_cpg_restart";
        row.index = i;
        row.leg_time = leg.time_s;
        row.leg_energy = leg.energy_j;
        row.attempts = leg.attempts;
        if (leg.outcome != SwimBackMode::kReady) {
          // The operator puts the fish at the exact start.
          ++operator_calls;
          RolloutResult r = runEpisode(sim, task, c, nullptr);
          row.start = task.start;
          row.m = r.metrics;
          end = r.end;
        } else {
          row.start = leg.next.pose;
          TaskSpec t = task;
          t.start = row.start;
          if (framed) {
            TaskSpec f = framedTask(task, row.start);
            if (tank.whyTaskDoesNotFit(f, margin).empty()) {
              t = f;
              row.framed = true;
            } else {
              ++unframable;
            }
          }
          RolloutStart from = leg.next;
          if (variant == 2) {
            HopfCpg rest(c.params);
            rest.reset();
            from.cpg = rest.state();
          }
          RolloutResult r = runEpisode(sim, t, c, &from);
          row.m = r.metrics;
          end = r.end;
        }
        if (!end) throw std::runtime_error("an episode ended without its end state");
        leg_time.push_back(row.leg_time);
        attempts.push_back(row.attempts);
        leg_energy.push_back(row.leg_energy);
        episode_time.push_back(row.m.duration_s);
        episode_energy.push_back(row.m.energy_j);
        back[variant].push_back(row);
      }
    }
    std::vector<double> off, head;
    for (const Row& r : back[0]) {
      off.push_back(std::hypot(r.start.x - task.start.x, r.start.y - task.start.y));
      head.push_back(std::abs(std::remainder(r.start.yaw - task.start.yaw, 2 * M_PI)));
    }
    std::printf("controller %s, task %s, tank %s\n", results.c_str(), task.name.c_str(), toText(tank).c_str());
    printSpread("exact starts", exact);
    printSpread("swim-back starts", back[0]);
    printSpread("swim-back, framed", back[1]);
    printSpread("framed, CPG restarted", back[2]);
    std::printf("swim-back starts (as given): %s m from the start, heading %s rad off\n",
                formatSpread(spreadOf(off), "%.3f").c_str(), formatSpread(spreadOf(head), "%.3f").c_str());
    double sum_lt = 0, sum_le = 0, sum_et = 0, sum_ee = 0;
    for (std::size_t i = 0; i < leg_time.size(); ++i) {
      sum_lt += leg_time[i];
      sum_le += leg_energy[i];
      sum_et += episode_time[i];
      sum_ee += episode_energy[i];
    }
    std::printf("return legs (%zu): time %s s, energy %s J, attempts %s per leg; %.0f %% of the time and %.0f %% of the energy; "
                "%d operator calls, %d framed tasks that did not fit the tank\n",
                leg_time.size(), formatSpread(spreadOf(leg_time), "%.1f").c_str(),
                formatSpread(spreadOf(leg_energy), "%.1f").c_str(), formatSpread(spreadOf(attempts), "%.0f").c_str(), 100.0 * sum_lt / (sum_lt + sum_et),
                100.0 * sum_le / (sum_le + sum_ee), operator_calls, unframable);
    if (tracked) std::printf("tracker: the fish held %.1f s in all for want of a fresh estimate\n", held_s);
    if (!csv.empty()) {
      std::ofstream out(csv);
      out << "kind,index,start_x,start_y,start_yaw,framed,score,energy_per_m,deviation_pct,success,leg_time_s,"
             "leg_energy_j,attempts\n";
      for (const std::vector<Row>* rows : {&exact, &back[0], &back[1], &back[2]}) {
        for (const Row& r : *rows) {
          out << r.kind << "," << r.index << "," << r.start.x << "," << r.start.y << "," << r.start.yaw << ","
              << r.framed << "," << r.m.score << "," << r.m.energy_per_m << "," << r.m.deviation_pct << ","
              << r.m.success << "," << r.leg_time << "," << r.leg_energy << "," << r.attempts << "\n";
        }
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swim_back_spread: %s\n", e.what());
    return 1;
  }
  return 0;
}
