// evaluate_robustness: how a trained controller fares in worlds it was not trained in. Runs a results
// folder's controller (cpg_params.yaml + policy.bin, the compensator acting with its mean as
// AscTrainer::evaluate does; without policy.bin the CPG alone), optionally the same CPG without its
// compensator and a second results folder (e.g. ES alone), over the documented grid of one-at-a-time
// perturbations (robustness_grid.h) or a seeded sample of config/randomisation.yaml's worlds, and
// prints per controller and perturbation family: success rate, final deviation median and max,
// energy per metre (median). --csv / --json write one row per (controller, world) for plotting.
// Every episode is independent and results go to slots by index, so any --threads gives the same
// numbers.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "asc_fish/core/episode/policy_compensation.h"
#include "asc_fish/core/util/atomic_file.h"
#include "asc_fish/core/episode/heading_feedback.h"
#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/learning/compensator_observation.h"
#include "asc_fish/core/learning/sac.h"
#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/episode/robustness_grid.h"
#include "asc_fish/core/episode/rollout.h"
#include "asc_fish/core/training/path_controller.h"
#include "asc_fish/core/training/results_io.h"
#include "asc_fish/core/episode/task.h"
#include "asc_fish/core/util/spread.h"
#include "asc_fish/core/util/thread_pool.h"
#include "asc_fish/core/util/tool_args.h"
#include "asc_fish/core/sim/world_randomiser.h"

using namespace asc_fish;
namespace fs = std::filesystem;

namespace {

const char* kUsage =
    "usage: evaluate_robustness --task TASK.yaml --results DIR (--grid | --sample N [--seed S])\n"
    "                           [--cpg-only] [--prior-only] [--feedback GAIN [--feedback-law heading|course]\n"
    "                           [--feedback-limit K]] [--compare DIR2] [--label NAME]\n"
    "                           [--compare-label NAME]\n"
    "                           [--randomisation FILE] [--model MODEL.xml] [--threads T]\n"
    "                           [--csv FILE] [--json FILE] [--trajectories DIR]\n"
    "  --task           the task the controllers are evaluated on (config/task1.yaml, ...)\n"
    "  --results        a train_asc results folder: cpg_params.yaml and, if present, policy.bin\n"
    "  --grid           the one-at-a-time grid of docs/robustness.md (fluid +-20 %, K_p +-25 %,\n"
    "                   masses +-10 %, currents 1.5 and 3 cm/s towards 8 directions, start heading\n"
    "                   +-5/10 deg, delay 1-2 ticks, observation noise)\n"
    "  --sample N       N worlds drawn by WorldRandomiser from --randomisation, episodes 0..N-1 of\n"
    "  --seed S         seed S (default 1)\n"
    "  --cpg-only       also run the results' CPG without its compensator\n"
    "  --prior-only     also run the results' controller with its policy's prior alone: the actor's\n"
    "                   network zeroed, so the mean is the prior (compensator.course_prior; docs/sac.md)\n"
    "  --feedback GAIN  also run the results' CPG with the reference heading law instead of its\n"
    "                   compensator: u = -GAIN * heading error (rad/rad) on every joint, within\n"
    "                   +-K_l of its policy.bin (0.02 rad without one) (heading_feedback.h)\n"
    "  --feedback-law   heading (default) or course: the law on the course error, bearing minus\n"
    "                   the filtered direction of travel (CourseFeedback)\n"
    "  --feedback-limit K  the law's limit in rad instead of the policy's K_l\n"
    "  --compare DIR2   also run another results folder (e.g. --baseline es), same worlds\n"
    "  --label, --compare-label   names of the two folders in the table (default: their names)\n"
    "  --randomisation  ranges for --sample and the grid's noise (default config/randomisation.yaml)\n"
    "  --model          the nominal fish model (default models/fish.xml)\n"
    "  --threads T      worker threads (default 1); the numbers do not depend on it\n"
    "  --csv FILE       one row per (controller, world)\n"
    "  --json FILE      {\"summary\": [..per controller and family..], \"worlds\": [..rows..]}\n"
    "  --trajectories DIR  write DIR/<controller>__<world>.csv (docs/formats.md trajectory.csv)\n"
    "Exit status: 0 done, 1 an error (named), 2 a usage error.\n";

struct Controller {
  std::string label;
  CpgParams params;
  std::string policy_path;     // empty: the CPG alone (or with the heading law)
  double feedback_gain = -1.0;  // >= 0: the reference heading law instead of a policy
  bool prior_only = false;      // the policy with its actor's network zeroed: its prior alone
};

Controller loadController(const std::string& dir, const std::string& label, bool with_policy) {
  Controller c;
  c.label = label;
  const std::string params = (fs::path(dir) / "cpg_params.yaml").string();
  if (!fs::exists(params)) throw std::runtime_error("results folder '" + dir + "' has no cpg_params.yaml");
  c.params = loadCpgParams(params);
  const std::string policy = (fs::path(dir) / "policy.bin").string();
  // Without policy.bin the CPG runs alone whatever summary.json says; with it, summary.json must say
  // whether the policy is part of the result (a folder of a CPG file alone needs no summary).
  if (!with_policy || !fs::exists(policy)) return c;
  if (readFinalUsesCompensator(dir)) {
    c.policy_path = policy;
  } else {
    std::cerr << "evaluate_robustness: " << dir << ": summary.json says final_uses_compensator false: '" << label
              << "' runs its CPG alone (as run.launch policy:=none)\n";
  }
  return c;
}

std::unique_ptr<Compensator> loadPolicy(const std::string& path, double* action_scale) {
  // The file names its own algorithm, sizes and scale; load() checks them again (as evaluate_gait).
  std::unique_ptr<Compensator> p = loadPolicyCompensator(path);
  *action_scale = p->actionScale();
  return p;
}

std::string num(double v, int precision = 6) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : "nan";
  std::ostringstream o;
  o << std::setprecision(precision) << v;
  return o.str();
}
std::string jsonNum(double v) { return std::isfinite(v) ? num(v, 10) : "null"; }

struct Row {
  EpisodeMetrics m;
  std::string sim_message;
};

struct Summary {
  std::string controller, family;
  int worlds = 0, successes = 0;
  double deviation_median = 0, deviation_max = 0, energy_per_m_median = 0;
};

Summary summarise(const std::string& controller, const std::string& family, const std::vector<const Row*>& rows) {
  Summary s;
  s.controller = controller;
  s.family = family;
  std::vector<double> dev, epm;
  for (const Row* r : rows) {
    ++s.worlds;
    s.successes += r->m.success ? 1 : 0;
    dev.push_back(r->m.deviation_pct);
    epm.push_back(r->m.energy_per_m);
  }
  const Spread deviation = spreadOf(dev);
  s.deviation_median = deviation.median;
  s.deviation_max = deviation.max;
  s.energy_per_m_median = spreadOf(epm).median;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::string task_path, results, compare, label, compare_label, csv_path, json_path, trajectory_dir;
  std::string randomisation = defaultRandomisationConfigPath(), model = defaultModelPath();
  bool grid = false, cpg_only = false, prior_only = false;
  double feedback_gain = -1.0, feedback_limit = -1.0;
  std::string feedback_law = "heading";
  long sample = 0, seed = 1, threads = 1;
  ToolArgs args("evaluate_robustness", kUsage);
  args.texts({{"--task", &task_path}, {"--results", &results}, {"--compare", &compare}, {"--label", &label},
              {"--compare-label", &compare_label}, {"--randomisation", &randomisation}, {"--model", &model},
              {"--csv", &csv_path}, {"--json", &json_path}, {"--trajectories", &trajectory_dir},
              {"--feedback-law", &feedback_law}});
  args.switches({{"--grid", &grid}, {"--cpg-only", &cpg_only}, {"--prior-only", &prior_only}});
  args.numbers({{"--feedback", &feedback_gain, 0.0}, {"--feedback-limit", &feedback_limit, 1e-9}});
  args.integers({{"--sample", &sample, 1}, {"--seed", &seed, 0}, {"--threads", &threads, 1}});
  args.parse(argc, argv);
  if (task_path.empty()) args.fail("--task is required");
  if (results.empty()) args.fail("--results is required");
  if (grid == (sample > 0)) args.fail("give exactly one of --grid and --sample N");
  if (feedback_law != "heading" && feedback_law != "course") {
    args.fail("--feedback-law must be heading or course, got '" + feedback_law + "'");
  }
  try {
    const TaskSpec task = loadTaskSpec(task_path);
    const FishSim sim(model);
    const WorldParams nominal = worldParamsOf(*sim.model());
    const RandomisationConfig rc = loadRandomisationConfig(randomisation);

    std::vector<NamedWorld> worlds;
    if (grid) {
      worlds = robustnessGrid(nominal, rc.observation_noise);
    } else {
      const WorldRandomiser r(rc, nominal);
      for (long k = 0; k < sample; ++k) worlds.push_back({"sample", "sample_" + std::to_string(k), r.draw(seed, k)});
    }

    std::vector<Controller> controllers;
    const std::string name = label.empty() ? fs::path(results).lexically_normal().filename().string() : label;
    controllers.push_back(loadController(results, name.empty() ? "results" : name, true));
    if (cpg_only) controllers.push_back(loadController(results, controllers[0].label + "_cpg_only", false));
    if (prior_only) {
      if (controllers[0].policy_path.empty()) {
        throw std::runtime_error("--prior-only: results folder '" + results + "' has no policy in its result");
      }
      controllers.push_back(controllers[0]);
      controllers.back().label += "_prior_only";
      controllers.back().prior_only = true;
    }
    if (feedback_gain >= 0.0) {
      controllers.push_back(loadController(results, controllers[0].label + "_cpg_" + feedback_law + "_law", false));
      controllers.back().feedback_gain = feedback_gain;
    }
    if (!compare.empty()) {
      const std::string n2 = compare_label.empty() ? fs::path(compare).lexically_normal().filename().string() : compare_label;
      controllers.push_back(loadController(compare, n2.empty() ? "compare" : n2, true));
    }

    // One Rollout and one policy per (worker, controller): Rollout and Compensator::act are not
    // shared between threads.
    ThreadPool pool(threads);
    const int nc = static_cast<int>(controllers.size());
    std::vector<std::vector<std::unique_ptr<Compensator>>> policies(pool.size());
    std::vector<std::vector<std::unique_ptr<Rollout>>> rollouts(pool.size());
    double k_l = 0.02;  // the heading law's limit: the results' policy's, as the trainer's mux
    if (!controllers[0].policy_path.empty()) loadPolicy(controllers[0].policy_path, &k_l);
    if (feedback_limit > 0.0) k_l = feedback_limit;
    for (int w = 0; w < pool.size(); ++w) {
      for (const Controller& c : controllers) {
        ServoMuxConfig mux;
        double scale = c.feedback_gain >= 0.0 ? k_l : 0.0;
        policies[w].push_back(c.policy_path.empty() ? nullptr : loadPolicy(c.policy_path, &scale));
        if (c.prior_only) {
          auto* sac = dynamic_cast<Sac*>(policies[w].back().get());
          if (sac == nullptr || sac->config().prior.empty()) {
            throw std::runtime_error("--prior-only: policy file " + c.policy_path + " has no prior");
          }
          sac->actorNet().params().setZero();  // the mean is then prior . o (mirror or not)
        }
        // The trainer's mux: the compensation clamp widened to the policy's action scale.
        mux.compensation_limit = std::max(mux.compensation_limit, scale);
        rollouts[w].push_back(std::make_unique<Rollout>(sim, task, HopfCpg::Options{}, mux));
      }
    }
    if (!trajectory_dir.empty()) fs::create_directories(trajectory_dir);
    const int nw = static_cast<int>(worlds.size());
    std::vector<Row> rows(static_cast<size_t>(nc) * nw);
    pool.parallelFor(nc * nw, [&](int index, int worker) {
      const int c = index / nw, w = index % nw;
      Rollout::Options o;
      o.world = &worlds[w].world;
      o.record_trajectory = !trajectory_dir.empty();
      if (controllers[c].feedback_gain >= 0.0 && feedback_law == "course") {
        o.compensator = [law = CourseFeedback(controllers[c].feedback_gain, k_l)](
                            const FishState& s, const Eigen::Vector2d& target, const JointVector& u_g) mutable {
          return law(s, target, u_g);
        };
      } else if (controllers[c].feedback_gain >= 0.0) {
        o.compensator = [gain = controllers[c].feedback_gain, k_l](const FishState& s, const Eigen::Vector2d& target,
                                                                  const JointVector&) {
          return headingFeedback(s, target, gain, k_l);
        };
      } else if (Compensator* p = policies[worker][c].get()) {
        o.compensator = actingOnMean(p);
      }
      const RolloutResult r = rollouts[worker][c]->run(controllers[c].params, o);
      rows[index] = Row{r.metrics, r.sim_message};
      if (!trajectory_dir.empty()) {
        writeTrajectoryCsv((fs::path(trajectory_dir) / (controllers[c].label + "__" + worlds[w].name + ".csv")).string(),
                           r.trajectory);
      }
    });

    // Summaries: per controller, all worlds, then per family in grid order.
    std::vector<std::string> families;
    for (const NamedWorld& w : worlds) {
      if (std::find(families.begin(), families.end(), w.family) == families.end()) families.push_back(w.family);
    }
    std::vector<Summary> summaries;
    for (int c = 0; c < nc; ++c) {
      std::vector<const Row*> all;
      for (int w = 0; w < nw; ++w) all.push_back(&rows[c * nw + w]);
      summaries.push_back(summarise(controllers[c].label, "all", all));
      if (families.size() > 1) {
        for (const std::string& f : families) {
          std::vector<const Row*> some;
          for (int w = 0; w < nw; ++w) {
            if (worlds[w].family == f) some.push_back(&rows[c * nw + w]);
          }
          summaries.push_back(summarise(controllers[c].label, f, some));
        }
      }
    }

    std::cout << "task " << task.name << ", " << (grid ? "grid" : "sample of " + std::to_string(sample) + " (seed " + std::to_string(seed) + ")")
              << ", " << nw << " worlds\n";
    std::cout << "| controller | worlds | success (%) | deviation median (%) | deviation max (%) | energy/m median (J/m) |\n"
                 "|---|---|---|---|---|---|\n";
    for (const Summary& s : summaries) {
      std::cout << "| " << s.controller << (s.family == "all" ? "" : " / " + s.family) << " | " << s.worlds << " | "
                << num(100.0 * s.successes / std::max(1, s.worlds), 3) << " | " << num(s.deviation_median, 3) << " | "
                << num(s.deviation_max, 3) << " | " << num(s.energy_per_m_median, 3) << " |\n";
    }
    // Per world: deviation (%), '*' marking success, one column per controller.
    std::cout << "\n| world |";
    for (const Controller& c : controllers) std::cout << " " << c.label << " deviation (%) |";
    std::cout << "\n|---|";
    for (int c = 0; c < nc; ++c) std::cout << "---|";
    std::cout << "\n";
    for (int w = 0; w < nw; ++w) {
      std::cout << "| " << worlds[w].name << " |";
      for (int c = 0; c < nc; ++c) {
        const EpisodeMetrics& m = rows[c * nw + w].m;
        std::cout << " " << num(m.deviation_pct, 3) << (m.success ? " *" : "") << " |";
      }
      std::cout << "\n";
    }
    std::cout << "(* reached the goal)\n";

    auto worldColumns = [](const EpisodeWorld& e, const WorldParams& nom) {
      std::ostringstream o;
      o << num(e.params.body_fluid[0] / nom.body_fluid[0], 10) << "," << num(e.params.fin_fluid[0] / nom.fin_fluid[0], 10)
        << "," << num(e.params.kp, 10) << "," << num(e.params.mass_scale, 10) << "," << num(e.params.inertia_scale, 10)
        << "," << num(e.params.wind[0], 10) << "," << num(e.params.wind[1], 10) << "," << num(e.start_offset.x, 10) << ","
        << num(e.start_offset.y, 10) << "," << num(e.start_offset.yaw, 10) << "," << e.params.command_delay_ticks;
      return o.str();
    };
    if (!csv_path.empty()) {
      std::ostringstream csv;
      csv << "controller,family,world,success,deviation_pct,energy_per_m,energy_j,speed_mps,duration_s,reason,"
             "body_fluid_scale,fin_fluid_scale,kp,mass_scale,inertia_scale,wind_x,wind_y,start_dx,start_dy,start_dyaw,"
             "delay_ticks\n";
      for (int c = 0; c < nc; ++c) {
        for (int w = 0; w < nw; ++w) {
          const EpisodeMetrics& m = rows[c * nw + w].m;
          csv << controllers[c].label << "," << worlds[w].family << "," << worlds[w].name << "," << (m.success ? 1 : 0)
              << "," << num(m.deviation_pct, 10) << "," << num(m.energy_per_m, 10) << "," << num(m.energy_j, 10) << ","
              << num(m.speed_mps, 10) << "," << num(m.duration_s, 10) << "," << toString(m.reason) << ","
              << worldColumns(worlds[w].world, nominal) << "\n";
        }
      }
      writeFileAtomically(csv_path, csv.str());
    }
    if (!json_path.empty()) {
      std::ostringstream j;
      j << "{\"task\": \"" << task.name << "\", \"mode\": \"" << (grid ? "grid" : "sample") << "\", \"seed\": " << seed
        << ",\n \"summary\": [";
      for (size_t i = 0; i < summaries.size(); ++i) {
        const Summary& s = summaries[i];
        j << (i ? ",\n  " : "\n  ") << "{\"controller\": \"" << s.controller << "\", \"family\": \"" << s.family
          << "\", \"worlds\": " << s.worlds << ", \"success_rate\": " << jsonNum(double(s.successes) / std::max(1, s.worlds))
          << ", \"deviation_median_pct\": " << jsonNum(s.deviation_median) << ", \"deviation_max_pct\": "
          << jsonNum(s.deviation_max) << ", \"energy_per_m_median\": " << jsonNum(s.energy_per_m_median) << "}";
      }
      j << "],\n \"worlds\": [";
      for (int c = 0; c < nc; ++c) {
        for (int w = 0; w < nw; ++w) {
          const EpisodeMetrics& m = rows[c * nw + w].m;
          j << ((c || w) ? ",\n  " : "\n  ") << "{\"controller\": \"" << controllers[c].label << "\", \"family\": \""
            << worlds[w].family << "\", \"world\": \"" << worlds[w].name << "\", \"success\": " << (m.success ? "true" : "false")
            << ", \"deviation_pct\": " << jsonNum(m.deviation_pct) << ", \"energy_per_m\": " << jsonNum(m.energy_per_m)
            << ", \"energy_j\": " << jsonNum(m.energy_j) << ", \"reason\": \"" << toString(m.reason) << "\", \"describe\": \""
            << describe(worlds[w].world) << "\"}";
        }
      }
      j << "]}\n";
      writeFileAtomically(json_path, j.str());
    }
    for (const Row& r : rows) {
      if (r.m.reason == DoneReason::kDiverged) std::cerr << "evaluate_robustness: a simulation diverged: " << r.sim_message << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "evaluate_robustness: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
