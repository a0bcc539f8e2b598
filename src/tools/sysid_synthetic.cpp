// The proof of system identification without a real fish: records the hidden fish
// (core/synthetic_fish.h) on two gaits, fits the start model to them, and checks the fit on a third,
// unseen gait. Prints the report, the recovered parameters against the truth, and writes the fitted
// model when --out is given.
// usage: sysid_synthetic --help.
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/sysid/fit_model_cli.h"
#include "asc_fish/core/sysid/replay.h"
#include "asc_fish/core/sim/sim_recording.h"
#include "asc_fish/core/sysid/synthetic_fish.h"
#include "asc_fish/core/sysid/system_identification.h"
#include "asc_fish/core/util/tool_args.h"

using namespace asc_fish;

namespace {

constexpr const char* kUsage =
    "usage: sysid_synthetic [--model PATH] [--seconds T] [--free K1,K2,..] [--delay-true N] [--delays 0,1,2]\n"
    "                       [--max-evals N] [--global-evals N] [--horizons S1,S2] [--threads N] [--out FITTED.xml]\n"
    "                       [--servo-zero Z1,Z2,Z3,Z4]\n"
    "Records the hidden fish on two gaits, fits the start model to them and checks the fit on a third,\n"
    "unseen gait (docs/system_identification.md). The flags are fit_model's; --seconds T is each\n"
    "recording's length (default 10 s), --delay-true N the hidden fish's command delay in ticks,\n"
    "--servo-zero the hidden fish's servo zeros (rad, joint1..joint4; default 0 0 0 0).\n";

}  // namespace

int main(int argc, char** argv) {
  std::string model = defaultModelPath();
  std::string out_path;
  // 10 s per recording: over 20 s the position error piles up and the cost gets rough enough that
  // BOBYQA stalls (docs/system_identification.md, "Recording length").
  double seconds = 10.0;
  long delay_true = 0, max_evals = 1000, global_evals = 0, threads = 1;
  std::string free_list, delay_list, horizon_list, zero_list;
  FitOptions options;
  ToolArgs args("sysid_synthetic", kUsage);
  args.texts({{"--model", &model}, {"--free", &free_list}, {"--delays", &delay_list}, {"--horizons", &horizon_list},
              {"--out", &out_path}, {"--servo-zero", &zero_list}});
  args.numbers({{"--seconds", &seconds, 1.0, 600.0}});
  args.integers({{"--delay-true", &delay_true, 0, 100}, {"--max-evals", &max_evals, 1, 1000000},
                 {"--global-evals", &global_evals, 0, 1000000}, {"--threads", &threads, 1, 256}});
  args.parse(argc, argv);
  if (const std::string why = readDelayList(delay_list, &options.delays); !why.empty()) args.fail(why);
  if (const std::string why = readHorizonList(horizon_list, &options.horizons); !why.empty()) args.fail(why);
  const std::vector<std::string> free_specs = splitList(free_list);
  std::array<double, kNumJoints> zero_true{0.0, 0.0, 0.0, 0.0};
  if (!zero_list.empty()) {
    const std::vector<std::string> zeros = splitList(zero_list);
    if (zeros.size() != static_cast<std::size_t>(kNumJoints)) args.fail("--servo-zero needs 4 numbers, got '" + zero_list + "'");
    for (int i = 0; i < kNumJoints; ++i) {
      if (!parseDouble(zeros[i], &zero_true[i])) args.fail("--servo-zero: '" + zeros[i] + "' is not a number");
    }
  }
  options.max_evaluations = static_cast<int>(max_evals);
  options.global_evaluations = static_cast<int>(global_evals);
  options.threads = static_cast<int>(threads);
  try {
    FishSim start_sim(model);
    const WorldParams start = worldParamsOf(*start_sim.model());
    WorldParams truth = hiddenFish(start);
    truth.command_delay_ticks = static_cast<int>(delay_true);
    truth.servo_zero = zero_true;  // validated (named) by applyWorldParams
    FishSim hidden(start_sim);
    applyWorldParams(truth, *start_sim.model(), hidden.mutableModel());

    std::vector<Recording> recordings;
    for (const NamedGait& g : fitGaits()) {
      recordings.push_back(cleanRecording(simulateRecording(&hidden, g.gait, seconds, g.name, static_cast<int>(delay_true)), {}, nullptr));
    }
    // The same default as fit_model: the non-zero fluid coefficients of both classes, and K_p.
    if (free_specs.empty()) {
      options.free = defaultFreeParameters(start);
      options.free.push_back({"kp", start.kp / 3.0, start.kp * 3.0});
      for (const FreeParameter& z : servoZeroFreeParameters(start)) options.free.push_back(z);
    } else {
      options.free = parseFreeParameters(free_specs, start);
    }
    SystemIdentifier identifier(start_sim, recordings, options.threads);
    const FitResult result = identifier.fit(start, options);
    std::cout << formatFitReport(result);

    std::printf("\nRecovered vs truth\nparameter | truth | fitted | error\n");
    for (const ParameterEstimate& p : result.parameters) {
      const double t = worldParam(truth, p.key);
      if (absoluteFitUnit(p.key) > 0.0) {
        std::printf("%s | %.5g | %.5g | %+.4f\n", p.key.c_str(), t, p.fitted, p.fitted - t);
      } else {
        std::printf("%s | %.5g | %.5g | %+.2f %%\n", p.key.c_str(), t, p.fitted, 100.0 * (p.fitted / t - 1.0));
      }
    }
    std::printf("command delay | %d | %d |\n", truth.command_delay_ticks, result.fitted.command_delay_ticks);
    std::printf("\nIdentifiable combinations, fitted vs truth\n");
    for (const ParameterCombination& c : result.combinations) {
      if (!c.identifiable) continue;
      std::printf("sensitivity %.5f: error %+.2f %%\n", c.sensitivity, 100.0 * combinationRelativeError(c, result.fitted, truth));
    }

    // The unseen gait: recorded on the hidden fish, replayed on the start and the fitted model.
    const NamedGait unseen = unseenGait();
    const Recording validation = cleanRecording(simulateRecording(&hidden, unseen.gait, seconds, unseen.name, static_cast<int>(delay_true)), {}, nullptr);
    SystemIdentifier check(start_sim, {validation}, 1);
    std::vector<TrajectoryErrorSummary> before, after;
    check.residuals(start, options.scales, &before);
    check.residuals(result.fitted, options.scales, &after);
    std::printf("\nUnseen gait '%s' (%.0f s, tracked speed %.4f m/s)\n", unseen.name.c_str(), seconds,
                after[0].mean_tracked_speed);
    std::printf("mean velocity error: start model %.4f m/s, fitted model %.4f m/s\n", before[0].mean_velocity_error,
                after[0].mean_velocity_error);
    std::printf("mean speed error:    start model %.4f m/s, fitted model %.4f m/s\n", before[0].mean_speed_error,
                after[0].mean_speed_error);
    std::printf("rms position error:  start model %.4f m, fitted model %.4f m\n", before[0].rms_position,
                after[0].rms_position);
    if (!out_path.empty()) {
      writeModelXml(model, result.fitted, out_path,
                    "Fitted by sysid_synthetic to the hidden fish (core/synthetic_fish.h); command delay " +
                        std::to_string(result.fitted.command_delay_ticks) + " ticks.");
      std::printf("wrote %s\n", out_path.c_str());
    }
  } catch (const std::exception& e) {
    std::cerr << "sysid_synthetic: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
