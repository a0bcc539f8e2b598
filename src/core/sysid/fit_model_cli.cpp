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
                         and fin classes, and kp; bounds default to start/3 .. start*3)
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
  bool horizons_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      out << kUsage;
      return 0;
    }
    if (a.rfind("--", 0) != 0) {
      bags.push_back(a);
      continue;
    }
    if (i + 1 >= argc) {
      err << "fit_model: " << a << " needs a value\n" << kUsage;
      return 2;
    }
    const std::string v = argv[++i];
    try {
      if (a == "--model") model = v;
      else if (a == "--out") out_path = v;
      else if (a == "--report") report_path = v;
      else if (a == "--command-topic") topics.command = v;
      else if (a == "--pose-topic") topics.pose = v;
      else if (a == "--joint-topic") topics.joints = v;
      else if (a == "--free") free_specs = splitList(v);
      else if (a == "--delays") {
        options.delays.clear();
        for (const auto& d : splitList(v)) options.delays.push_back(std::stoi(d));
      } else if (a == "--validate") validation_bags.push_back(v);
      else if (a == "--max-evals") options.max_evaluations = std::stoi(v);
      else if (a == "--global-evals") options.global_evaluations = std::stoi(v);
      else if (a == "--horizons") {
        horizons_given = true;
        for (const auto& h : splitList(v)) {
          if (h != "none") options.horizons.push_back(std::stod(h));
        }
      }
      else if (a == "--threads") options.threads = std::stoi(v);
      else if (a == "--max-gap") cleaning.max_gap = std::stod(v);
      else if (a == "--outlier-distance") cleaning.outlier_distance = std::stod(v);
      else if (a == "--position-scale") options.scales.position = std::stod(v);
      else if (a == "--heading-scale") options.scales.heading = std::stod(v);
      else if (a == "--velocity-scale") options.scales.velocity = std::stod(v);
      else if (a == "--huber") options.huber = std::stod(v);
      else {
        err << "fit_model: unknown flag " << a << "\n" << kUsage;
        return 2;
      }
    } catch (const std::logic_error&) {
      err << "fit_model: " << a << ": '" << v << "' is not a number\n";
      return 2;
    }
  }
  if (bags.empty()) {
    err << "fit_model: no recordings given\n" << kUsage;
    return 2;
  }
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
