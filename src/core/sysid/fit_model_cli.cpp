#include "asc_fish/core/sysid/fit_model_cli.h"

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <vector>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/sysid/system_identification.h"
#include "asc_fish/core/util/tool_args.h"
#include "asc_fish/core/sim/world_params.h"

namespace asc_fish {
namespace {

constexpr const char* kUsage = R"(usage: fit_model [flags] BAG [BAG ...]
Fits the fish model to recordings of the fish swimming (commands sent, tracked poses) and writes
the fitted model XML and a report.
  --model PATH           model to start from (default: the shipped models/fish.xml)
  --out PATH             fitted model XML (default: fitted_fish.xml)
  --report PATH          report (default: <out without .xml>_report.txt)
  --command-topic T      servo commands, asc_fish/JointCommand or sensor_msgs/JointState
                         (default /fish/servo_command)
  --pose-topic T         tracked pose, nav_msgs/Odometry (default /fish/odom)
  --joint-topic T        joint states, optional (default /fish/joint_states)
  --free K[:LO:HI],...   parameters to fit (default: every non-zero fluid coefficient of the body
                         and fin classes, kp, and each servo's zero zero_joint1..4; bounds default
                         to start/3 .. start*3, a zero to start +-0.1 rad, a servo gain
                         gain_joint1..4 to start/1.3 .. start*1.3)
  --delays D,...         candidate command delays in control ticks (default 0)
  --validate BAG         a held-out recording, evaluated before and after, not fitted (repeatable)
  --max-evals N          evaluations of the local optimiser per delay (default 1000)
  --global-evals N       a global stage (CRS2) of N evaluations first (default 0: none)
  --horizons S1,S2,...   fit the first S1 s of each recording, then S2 s, ..., then all
                         (default: 5, 10, 20, ... s below the longest recording when it is
                         longer than 12 s; "none": all at once)
  --threads N            recordings replayed in parallel (default 2)
  --max-gap S            longest gap allowed between messages of a topic (default 1.0 s)
  --outlier-distance M   tracker jump treated as an outlier (default 0.1 m)
  --position-scale M, --heading-scale RAD, --velocity-scale MPS, --huber K   error scales and loss
)";

std::string summaryLine(const TrajectoryErrorSummary& s) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(4) << "mean velocity error " << s.mean_velocity_error << " m/s, mean speed error "
    << s.mean_speed_error << " m/s, rms position " << s.rms_position << " m, rms heading " << s.rms_heading
    << " rad (tracked speed " << s.mean_tracked_speed << " m/s)";
  return o.str();
}

}  // namespace

std::string readDelayList(const std::string& list, std::vector<int>* out) {
  if (list.empty()) return "";
  out->clear();
  for (const auto& d : splitList(list)) {
    long ticks = 0;
    if (!parseLong(d, &ticks) || ticks < 0 || ticks > 100) return "--delays needs whole numbers in [0, 100], got '" + d + "'";
    out->push_back(static_cast<int>(ticks));
  }
  return "";
}

std::string readHorizonList(const std::string& list, std::vector<double>* out) {
  for (const auto& h : splitList(list)) {
    double seconds = 0.0;
    if (h == "none") continue;
    if (!parseDouble(h, &seconds) || seconds <= 0.0) return "--horizons needs seconds > 0 or 'none', got '" + h + "'";
    out->push_back(seconds);
  }
  return "";
}

int fitModelMain(int argc, const char* const* argv, const RecordingReader& reader, std::ostream& out,
                 std::ostream& err) {
  std::string model = defaultModelPath();
  std::string out_path = "fitted_fish.xml";
  std::string report_path;
  RecordingTopics topics;
  std::vector<std::string> free_specs;
  std::vector<std::string> bags, validation_bags;
  FitOptions options;
  options.max_evaluations = 1000;
  options.threads = 2;
  CleaningOptions cleaning;
  std::string free_list, delay_list, horizon_list;
  long max_evals = options.max_evaluations, global_evals = 0, threads = options.threads;
  ToolArgs args("fit_model", kUsage);
  args.texts({{"--model", &model}, {"--out", &out_path}, {"--report", &report_path}, {"--command-topic", &topics.command},
              {"--pose-topic", &topics.pose}, {"--joint-topic", &topics.joints}, {"--free", &free_list},
              {"--delays", &delay_list}, {"--horizons", &horizon_list}});
  args.lists({{"--validate", &validation_bags}});
  args.integers({{"--max-evals", &max_evals, 1, 1000000}, {"--global-evals", &global_evals, 0, 1000000},
                 {"--threads", &threads, 1, 256}});
  constexpr double kPositive = 1e-12;  // a scale or distance of 0 would divide by zero
  args.numbers({{"--max-gap", &cleaning.max_gap, kPositive}, {"--outlier-distance", &cleaning.outlier_distance, kPositive},
                {"--position-scale", &options.scales.position, kPositive},
                {"--heading-scale", &options.scales.heading, kPositive},
                {"--velocity-scale", &options.scales.velocity, kPositive}, {"--huber", &options.huber, kPositive}});
  args.positionals(&bags);
  if (const int status = args.parse(argc, argv, out, err); status >= 0) return status;
  options.max_evaluations = static_cast<int>(max_evals);
  options.global_evaluations = static_cast<int>(global_evals);
  options.threads = static_cast<int>(threads);
  free_specs = splitList(free_list);
  if (const std::string why = readDelayList(delay_list, &options.delays); !why.empty()) return args.fail(why, err);
  if (const std::string why = readHorizonList(horizon_list, &options.horizons); !why.empty()) return args.fail(why, err);
  const bool horizons_given = !horizon_list.empty();
  if (bags.empty()) return args.fail("no recordings given (BAG ...)", err);
  if (report_path.empty()) {
    const std::string stem = out_path.size() > 4 && out_path.substr(out_path.size() - 4) == ".xml"
                                 ? out_path.substr(0, out_path.size() - 4)
                                 : out_path;
    report_path = stem + "_report.txt";
  }
  try {
    FishSim start_sim(model);
    const WorldParams start = worldParamsOf(*start_sim.model());
    if (free_specs.empty()) {
      options.free = defaultFreeParameters(start);
      options.free.push_back({"kp", start.kp / 3.0, start.kp * 3.0});
      for (const FreeParameter& z : servoZeroFreeParameters(start)) options.free.push_back(z);
    } else {
      options.free = parseFreeParameters(free_specs, start);
    }
    std::ostringstream report;
    report << "fit_model: start model " << model << "\n";
    auto load = [&](const std::string& path) {
      CleaningReport cr;
      Recording r = cleanRecording(reader(path, topics), cleaning, &cr);
      report << "recording " << path << ": " << r.commands.size() << " commands, " << r.poses.size() << " poses ("
             << cr.pose_outliers << " tracker outliers dropped)\n";
      for (const auto& note : cr.notes) report << "  " << note << "\n";
      return r;
    };
    std::vector<Recording> recordings, held_out;
    for (const auto& b : bags) recordings.push_back(load(b));
    for (const auto& b : validation_bags) held_out.push_back(load(b));
    if (!horizons_given) {
      // Measured: 10 s recordings fit in one stage; 20 s ones stalled until fitted 5 s, 10 s, all.
      double longest = 0.0;
      for (const auto& r : recordings) {
        longest = std::max(longest, std::min(r.commands.back().t, r.poses.back().t) -
                                        std::max(r.commands.front().t, r.poses.front().t));
      }
      for (double h = 5.0; longest > 12.0 && h < longest - 2.0; h *= 2.0) options.horizons.push_back(h);
      if (!options.horizons.empty()) {
        report << "recordings up to " << longest << " s long: horizon continuation over";
        for (double h : options.horizons) report << " " << h << " s,";
        report << " all\n";
      }
    }
    // What was loaded is shown before the fit, which takes minutes.
    const std::size_t shown = report.str().size();
    out << report.str() << std::flush;
    SystemIdentifier identifier(start_sim, recordings, options.threads);
    const FitResult result = identifier.fit(start, options);
    report << "\n" << formatFitReport(result);
    if (!held_out.empty()) {
      SystemIdentifier check(start_sim, held_out, options.threads);
      std::vector<TrajectoryErrorSummary> before, after;
      check.residuals(start, options.scales, &before);
      check.residuals(result.fitted, options.scales, &after);
      report << "\nHeld-out recordings (not fitted)\n";
      for (std::size_t i = 0; i < held_out.size(); ++i) {
        report << held_out[i].name << "\n  start:  " << summaryLine(before[i]) << "\n  fitted: " << summaryLine(after[i])
               << "\n";
      }
    }
    std::ostringstream comment;
    comment << "Fitted by fit_model from " << model << " to:";
    for (const auto& b : bags) comment << " " << b;
    comment << "\nCommand delay " << result.fitted.command_delay_ticks
            << " control ticks (not a model property: apply it where commands are sent).\n"
            << "Fit: mean velocity error " << result.error_start.mean_velocity_error << " -> "
            << result.error_fitted.mean_velocity_error << " m/s. Report: " << report_path;
    writeModelXml(model, result.fitted, out_path, comment.str());
    std::ofstream rf(report_path);
    rf << report.str();
    if (!rf) throw std::runtime_error("cannot write report '" + report_path + "'");
    out << report.str().substr(shown);
    out << "\nwrote " << out_path << " and " << report_path << "\n";
  } catch (const std::exception& e) {
    err << "fit_model: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace asc_fish
