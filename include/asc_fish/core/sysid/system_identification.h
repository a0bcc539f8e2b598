#pragma once
// System identification: fit WorldParams (fluid coefficients per geom class, K_p, mass/inertia
// scale, current; the command delay by trying candidates) so that replaying the recorded commands
// in the simulator reproduces the tracked trajectories.
//
// The optimiser is NLopt's BOBYQA (Powell): derivative-free, bound-constrained, and it builds a
// quadratic model of the cost from the evaluations it already has, so a fit of 5-12 parameters
// takes a few hundred replays (Nelder-Mead needs several times as many; a global population method
// such as CMA-ES or the project's ES needs thousands, each one a full replay of every recording).
// The cost has no analytic gradient (MuJoCo 2.2 has no derivatives of its fluid model), and a
// quadratic model is what a least-squares cost looks like near its minimum. An optional global stage
// (NLopt's CRS2 with local mutation) runs first when the start may be far off.
//
// Parameters are fitted in log space around the start (x_k = ln(theta_k / start_k)), so they are
// relative changes, such a free parameter must have a positive start, and identifiable combinations
// come out as products of powers (e.g. kutta_lift / blunt_drag). The parameters that are naturally
// zero or negative, a servo's zero (zero_joint1..4, rad) and the current (wind_x/y/z, m/s), are
// fitted as absolute changes instead, x_k = (theta_k - start_k) * ln(1.1) / 0.01: a change of 0.01
// weighs in the fit and its analysis as 10 % of a relative parameter does.
//
// A servo's zero is seen only through the body's motion: the joint_states of a fish behind a servo
// board are the board's targets, not measured angles, so they say nothing about it. A zero turns the
// fish (a constant bend), which the tracked heading and path show; how well each servo's zero can be
// told apart from the others' is what the combinations report.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/sysid/recording.h"
#include "asc_fish/core/util/thread_pool.h"
#include "asc_fish/core/sysid/trajectory_error.h"
#include "asc_fish/core/sim/world_params.h"

namespace asc_fish {

struct FreeParameter {
  std::string key;     // a worldParamKeys() entry
  double lower = 0.0;  // absolute bounds; 0 < lower <= start <= upper
  double upper = 0.0;
};

struct FitOptions {
  std::vector<FreeParameter> free;  // empty: defaultFreeParameters(start)
  std::vector<int> delays{0};       // candidate command delays (ticks); the best one is kept
  ErrorScales scales;
  double huber = 3.0;  // scaled residual beyond which the loss grows linearly (robust to outliers)
  int max_evaluations = 400;         // of the local stage, per candidate delay
  double relative_tolerance = 1e-4;  // on the parameters (relative)
  int global_evaluations = 0;        // > 0: a CRS2 global stage of this many evaluations first
  // Horizon continuation: seconds of each recording the earlier local stages fit (increasing), the
  // last stage fitting all of it. A wrong model's position error piles up over a long recording and
  // roughens the cost; the first seconds bring the parameters close enough for the whole. Empty:
  // one stage.
  std::vector<double> horizons;
  int threads = 1;                   // recordings replayed in parallel
  void validate() const;             // throws std::invalid_argument naming the field
};

struct ParameterEstimate {
  std::string key;
  double start = 0.0;
  double fitted = 0.0;
  double lower = 0.0, upper = 0.0;
  // RMS change of the scaled residuals when this parameter alone grows by 10 % (a servo zero or the
  // current: by 0.01).
  double sensitivity = 0.0;
  bool at_bound = false;
};

// A direction in log-parameter space (unit vector over the free parameters) and how strongly the
// data see it: a singular vector of the residuals' Jacobian.
struct ParameterCombination {
  double sensitivity = 0.0;  // RMS residual change for a 10 % step along the direction
  std::vector<std::pair<std::string, double>> weights;  // key, component (|component| >= 0.05)
  bool identifiable = false;
};

struct FitResult {
  WorldParams start, fitted;
  double cost_start = 0.0, cost_fitted = 0.0;  // mean Huber loss of the scaled residuals
  TrajectoryErrorSummary error_start, error_fitted;
  std::vector<std::string> recording_names;
  std::vector<TrajectoryErrorSummary> per_recording_start, per_recording_fitted;
  std::vector<ParameterEstimate> parameters;
  std::vector<ParameterCombination> combinations;  // strongest first
  int evaluations = 0;
  double wall_seconds = 0.0;
  std::string optimiser;
  std::vector<std::pair<int, double>> delay_costs;  // (delay ticks, best cost) per candidate
};

// A direction is identifiable when its sensitivity is at least this fraction of the strongest one
// (a condition number of the Jacobian below 1 / kIdentifiableRatio).
constexpr double kIdentifiableRatio = 0.05;

class SystemIdentifier {
 public:
  // prototype: the model the fit starts from (its masses are the base of the scales). recordings:
  // cleaned (cleanRecording). Throws std::invalid_argument when there are none.
  SystemIdentifier(const FishSim& prototype, std::vector<Recording> recordings, int threads = 1);
  ~SystemIdentifier();
  SystemIdentifier(const SystemIdentifier&) = delete;
  SystemIdentifier& operator=(const SystemIdentifier&) = delete;

  // The scaled residuals of all recordings for p (delay from p.command_delay_ticks); per_recording
  // (may be null) gets each recording's error summary.
  std::vector<double> residuals(const WorldParams& p, const ErrorScales& scales,
                                std::vector<TrajectoryErrorSummary>* per_recording = nullptr);
  // Mean Huber loss of the residuals.
  double cost(const WorldParams& p, const ErrorScales& scales, double huber);

  FitResult fit(const WorldParams& start, const FitOptions& options);

  // Sensitivities and singular directions at p over the given parameters (central differences of
  // 2 % in log space). Fills estimates' sensitivity and combinations.
  void analyse(const WorldParams& p, const std::vector<std::string>& keys, const ErrorScales& scales,
               std::vector<double>* sensitivities, std::vector<ParameterCombination>* combinations);

  int evaluations() const { return evaluations_; }
  const std::vector<Recording>& recordings() const { return recordings_; }

 private:
  std::vector<Recording> recordings_;
  std::vector<FishSim> sims_;  // one per recording: they replay in parallel
  MjModelPtr base_;
  int evaluations_ = 0;
  std::unique_ptr<ThreadPool> pool_;
};

// A free parameter's unit when it is fitted as an absolute change (0.01 for zero_joint* and wind_*);
// 0 for a relative (log-space) one.
double absoluteFitUnit(const std::string& key);
// The fit's coordinate of value for a parameter that starts at start, and back.
double fitCoordinate(const std::string& key, double start, double value);
double fromFitCoordinate(const std::string& key, double start, double x);

// How far from its start a servo zero is searched by default (rad).
constexpr double kServoZeroSpan = 0.1;

// The fluid coefficients with a positive start (both classes; a zero coefficient such as Magnus
// lift stays off), bounded to [start / 3, start * 3].
std::vector<FreeParameter> defaultFreeParameters(const WorldParams& start);
// The four servo zeros, each bounded to start +- kServoZeroSpan (within WorldParams' +-kMaxServoZero).
std::vector<FreeParameter> servoZeroFreeParameters(const WorldParams& start);
// Parses "key" or "key:lower:upper" entries; a bare key gets [start / 3, start * 3] (a servo gain
// [start / 1.3, start * 1.3], a servo zero start +- kServoZeroSpan, the current start +- 0.1 m/s,
// each within what WorldParams accepts). Throws std::invalid_argument naming the bad entry, or a
// bound WorldParams refuses.
std::vector<FreeParameter> parseFreeParameters(const std::vector<std::string>& specs, const WorldParams& start);

// A plain-text report: error before/after per recording, parameters, sensitivities, combinations.
std::string formatFitReport(const FitResult& result);

// The relative error of a combination between two parameter sets: exp(sum_k w_k ln(a_k / b_k)) - 1.
double combinationRelativeError(const ParameterCombination& c, const WorldParams& a, const WorldParams& b);

}  // namespace asc_fish
