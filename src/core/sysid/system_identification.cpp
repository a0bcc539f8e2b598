#include "asc_fish/core/sysid/system_identification.h"

#include <nlopt.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "asc_fish/core/sysid/replay.h"

namespace asc_fish {
namespace {

const double kTenPercent = std::log(1.1);
constexpr double kDifferenceStep = 0.02;  // log space: +-2 %, well above the replay's round-off

double huberLoss(double r, double delta) {
  const double a = std::abs(r);
  return a <= delta ? 0.5 * r * r : delta * (a - 0.5 * delta);
}

std::string fmt(double v, int precision = 4) {
  std::ostringstream s;
  s << std::setprecision(precision) << v;
  return s.str();
}

// NLopt is a C library: its callback gets the objective through a void pointer, and an exception
// must not cross it, so it is kept and rethrown after nlopt_optimize returns.
struct Objective {
  std::function<double(const double*)> f;
  std::exception_ptr error;
  nlopt_opt opt = nullptr;
};

double nloptCallback(unsigned, const double* x, double* grad, void* data) {
  auto* obj = static_cast<Objective*>(data);
  if (grad) return std::numeric_limits<double>::quiet_NaN();  // only derivative-free algorithms are used
  try {
    return obj->f(x);
  } catch (...) {
    obj->error = std::current_exception();
    nlopt_force_stop(obj->opt);
    return std::numeric_limits<double>::max();
  }
}

struct NloptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};

// Minimises objective over box [lower, upper] from x (updated in place); returns the minimum.
double minimise(nlopt_algorithm algorithm, const std::function<double(const double*)>& f, const std::vector<double>& lower,
                const std::vector<double>& upper, int max_evaluations, double xtol, std::vector<double>* x) {
  const unsigned n = static_cast<unsigned>(x->size());
  std::unique_ptr<nlopt_opt_s, NloptDeleter> opt(nlopt_create(algorithm, n));
  if (!opt) throw std::runtime_error("NLopt: cannot create the optimiser");
  Objective obj{f, nullptr, opt.get()};
  nlopt_set_min_objective(opt.get(), nloptCallback, &obj);
  nlopt_set_lower_bounds(opt.get(), lower.data());
  nlopt_set_upper_bounds(opt.get(), upper.data());
  nlopt_set_maxeval(opt.get(), max_evaluations);
  nlopt_set_xtol_rel(opt.get(), xtol);
  nlopt_set_xtol_abs1(opt.get(), xtol);
  std::vector<double> step(n);
  for (unsigned k = 0; k < n; ++k) step[k] = std::min(0.1, 0.5 * (upper[k] - lower[k]));
  nlopt_set_initial_step(opt.get(), step.data());
  double value = 0.0;
  const nlopt_result result = nlopt_optimize(opt.get(), x->data(), &value);
  if (obj.error) std::rethrow_exception(obj.error);
  if (result < 0 && result != NLOPT_ROUNDOFF_LIMITED) {
    throw std::runtime_error(std::string("NLopt ") + nlopt_algorithm_name(algorithm) + " failed: " +
                             nlopt_result_to_string(result));
  }
  return value;
}

}  // namespace

double absoluteFitUnit(const std::string& key) {
  if (key.rfind("zero_joint", 0) == 0) return 0.01;  // rad
  if (key.rfind("wind_", 0) == 0) return 0.01;       // m/s
  return 0.0;
}

double fitCoordinate(const std::string& key, double start, double value) {
  const double unit = absoluteFitUnit(key);
  return unit > 0.0 ? (value - start) * kTenPercent / unit : std::log(value / start);
}

double fromFitCoordinate(const std::string& key, double start, double x) {
  const double unit = absoluteFitUnit(key);
  return unit > 0.0 ? start + x * unit / kTenPercent : start * std::exp(x);
}

void FitOptions::validate() const {
  if (delays.empty()) throw std::invalid_argument("fit option delays must list at least one candidate");
  for (int d : delays) {
    if (d < 0) throw std::invalid_argument("fit option delays: " + std::to_string(d) + " is negative");
  }
  scales.validate();
  if (!(huber > 0.0) || !std::isfinite(huber)) throw std::invalid_argument("fit option huber must be > 0, got " + fmt(huber));
  if (max_evaluations < 1) throw std::invalid_argument("fit option max_evaluations must be >= 1");
  if (!(relative_tolerance > 0.0)) throw std::invalid_argument("fit option relative_tolerance must be > 0");
  if (global_evaluations < 0) throw std::invalid_argument("fit option global_evaluations must be >= 0");
  if (threads < 1) throw std::invalid_argument("fit option threads must be >= 1");
  for (std::size_t i = 0; i < horizons.size(); ++i) {
    if (!(horizons[i] > 0.0) || !std::isfinite(horizons[i]) || (i > 0 && horizons[i] <= horizons[i - 1])) {
      throw std::invalid_argument("fit option horizons must be positive and increasing, got " + fmt(horizons[i]));
    }
  }
}

namespace {

// The first `seconds` of a recording, from the start of its replay.
Recording truncated(const Recording& r, double seconds) {
  Recording out = r;
  const double end = std::max(r.commands.front().t, r.poses.front().t) + seconds;
  auto cut = [end](auto& v) {
    while (v.size() > 1 && v.back().t > end) v.pop_back();
  };
  cut(out.commands);
  cut(out.poses);
  cut(out.joints);
  return out;
}

}  // namespace

SystemIdentifier::SystemIdentifier(const FishSim& prototype, std::vector<Recording> recordings, int threads)
    : recordings_(std::move(recordings)),
      base_(mj_copyModel(nullptr, prototype.model())),
      pool_(std::make_unique<ThreadPool>(std::max(1, threads))) {
  if (recordings_.empty()) throw std::invalid_argument("system identification needs at least one recording");
  sims_.reserve(recordings_.size());
  for (std::size_t i = 0; i < recordings_.size(); ++i) sims_.emplace_back(prototype);
}

SystemIdentifier::~SystemIdentifier() = default;

std::vector<double> SystemIdentifier::residuals(const WorldParams& p, const ErrorScales& scales,
                                                std::vector<TrajectoryErrorSummary>* per_recording) {
  p.validate();
  const int n = static_cast<int>(recordings_.size());
  std::vector<std::vector<double>> parts(n);
  std::vector<TrajectoryErrorSummary> summaries(n);
  pool_->parallelFor(n, [&](int i, int) {
    applyWorldParams(p, *base_, sims_[i].mutableModel());
    const SimTrajectory traj = replay(&sims_[i], recordings_[i], p.command_delay_ticks);
    appendTrajectoryResiduals(recordings_[i], traj, scales, &parts[i], &summaries[i]);
  });
  ++evaluations_;
  std::vector<double> all;
  for (auto& part : parts) all.insert(all.end(), part.begin(), part.end());
  if (per_recording) *per_recording = summaries;
  return all;
}

double SystemIdentifier::cost(const WorldParams& p, const ErrorScales& scales, double huber) {
  const std::vector<double> r = residuals(p, scales);
  double sum = 0.0;
  for (double v : r) sum += huberLoss(v, huber);
  return r.empty() ? 0.0 : sum / static_cast<double>(r.size());
}

void SystemIdentifier::analyse(const WorldParams& p, const std::vector<std::string>& keys, const ErrorScales& scales,
                               std::vector<double>* sensitivities, std::vector<ParameterCombination>* combinations) {
  const int n = static_cast<int>(keys.size());
  if (n == 0) throw std::invalid_argument("analyse: no parameters");
  std::vector<std::vector<double>> columns(n);
  std::size_t rows = 0;
  for (int k = 0; k < n; ++k) {
    const double value = worldParam(p, keys[k]);
    if (absoluteFitUnit(keys[k]) == 0.0 && !(value > 0.0)) {
      throw std::invalid_argument("analyse: parameter " + keys[k] + " must be positive (log scale)");
    }
    WorldParams plus = p, minus = p;
    setWorldParam(&plus, keys[k], fromFitCoordinate(keys[k], value, kDifferenceStep));
    setWorldParam(&minus, keys[k], fromFitCoordinate(keys[k], value, -kDifferenceStep));
    const std::vector<double> rp = residuals(plus, scales), rm = residuals(minus, scales);
    rows = rp.size();
    columns[k].resize(rows);
    for (std::size_t i = 0; i < rows; ++i) columns[k][i] = (rp[i] - rm[i]) / (2.0 * kDifferenceStep);
  }
  Eigen::MatrixXd jacobian(rows, n);
  for (int k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < rows; ++i) jacobian(static_cast<Eigen::Index>(i), k) = columns[k][i];
  }
  const double norm = kTenPercent / std::sqrt(std::max<double>(1.0, static_cast<double>(rows)));
  if (sensitivities) {
    sensitivities->resize(n);
    for (int k = 0; k < n; ++k) (*sensitivities)[k] = jacobian.col(k).norm() * norm;
  }
  if (combinations) {
    combinations->clear();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian, Eigen::ComputeThinV);
    const Eigen::VectorXd s = svd.singularValues();
    for (int j = 0; j < s.size(); ++j) {
      ParameterCombination c;
      c.sensitivity = s(j) * norm;
      c.identifiable = s(0) > 0.0 && s(j) >= kIdentifiableRatio * s(0);
      Eigen::VectorXd v = svd.matrixV().col(j);
      // A singular vector's sign is arbitrary: make the largest component positive.
      Eigen::Index biggest = 0;
      v.cwiseAbs().maxCoeff(&biggest);
      if (v(biggest) < 0.0) v = -v;
      for (int k = 0; k < n; ++k) {
        if (std::abs(v(k)) >= 0.05) c.weights.emplace_back(keys[k], v(k));
      }
      combinations->push_back(c);
    }
  }
}

FitResult SystemIdentifier::fit(const WorldParams& start, const FitOptions& options) {
  options.validate();
  start.validate();
  const auto clock_start = std::chrono::steady_clock::now();
  const int evaluations_before = evaluations_;
  const std::vector<FreeParameter> free = options.free.empty() ? defaultFreeParameters(start) : options.free;
  if (free.empty()) throw std::invalid_argument("system identification: no free parameters");
  const int n = static_cast<int>(free.size());
  std::vector<double> origin(n), lower(n), upper(n);
  for (int k = 0; k < n; ++k) {
    const FreeParameter& f = free[k];
    origin[k] = worldParam(start, f.key);  // throws on an unknown key
    const bool absolute = absoluteFitUnit(f.key) > 0.0;
    if (!absolute && !(origin[k] > 0.0)) {
      throw std::invalid_argument("free parameter " + f.key + " starts at " + fmt(origin[k]) +
                                  ": it is fitted as a relative change and needs a positive start");
    }
    if ((!absolute && !(f.lower > 0.0)) || !(f.lower <= origin[k]) || !(origin[k] <= f.upper) || !(f.lower < f.upper)) {
      throw std::invalid_argument("free parameter " + f.key + ": bounds [" + fmt(f.lower) + ", " + fmt(f.upper) +
                                  "] must satisfy " + (absolute ? "" : "0 < ") + "lower <= start (" + fmt(origin[k]) +
                                  ") <= upper, lower < upper");
    }
    lower[k] = fitCoordinate(f.key, origin[k], f.lower);
    upper[k] = fitCoordinate(f.key, origin[k], f.upper);
  }
  auto paramsAt = [&](const double* x, int delay) {
    WorldParams p = start;
    for (int k = 0; k < n; ++k) setWorldParam(&p, free[k].key, fromFitCoordinate(free[k].key, origin[k], x[k]));
    p.command_delay_ticks = delay;
    return p;
  };

  FitResult result;
  result.start = start;
  for (const auto& r : recordings_) result.recording_names.push_back(r.name);
  result.cost_start = cost(start, options.scales, options.huber);
  double best_cost = std::numeric_limits<double>::infinity();
  std::vector<double> best_x(n, 0.0);
  int best_delay = options.delays.front();
  for (int delay : options.delays) {
    std::vector<double> x(n, 0.0);
    auto f = [&](const double* xx) { return cost(paramsAt(xx, delay), options.scales, options.huber); };
    const std::vector<Recording> full = recordings_;
    for (std::size_t stage = 0; stage <= options.horizons.size(); ++stage) {
      recordings_ = full;
      if (stage < options.horizons.size()) {
        for (auto& r : recordings_) r = truncated(r, options.horizons[stage]);
      }
      try {
        if (stage == 0 && options.global_evaluations > 0) {
          minimise(NLOPT_GN_CRS2_LM, f, lower, upper, options.global_evaluations, options.relative_tolerance, &x);
        }
        if (stage < options.horizons.size()) {
          minimise(NLOPT_LN_BOBYQA, f, lower, upper, options.max_evaluations, options.relative_tolerance, &x);
        }
      } catch (...) {
        recordings_ = full;
        throw;
      }
    }
    const double value =
        minimise(NLOPT_LN_BOBYQA, f, lower, upper, options.max_evaluations, options.relative_tolerance, &x);
    result.delay_costs.emplace_back(delay, value);
    if (value < best_cost) {
      best_cost = value;
      best_x = x;
      best_delay = delay;
    }
  }
  result.fitted = paramsAt(best_x.data(), best_delay);
  result.cost_fitted = best_cost;
  result.optimiser = options.global_evaluations > 0 ? "NLopt GN_CRS2_LM then LN_BOBYQA" : "NLopt LN_BOBYQA";
  if (!options.horizons.empty()) {
    result.optimiser += " with horizon continuation (";
    for (double h : options.horizons) result.optimiser += fmt(h) + " s, ";
    result.optimiser += "all)";
  }

  residuals(start, options.scales, &result.per_recording_start);
  residuals(result.fitted, options.scales, &result.per_recording_fitted);
  result.error_start = combine(result.per_recording_start);
  result.error_fitted = combine(result.per_recording_fitted);

  std::vector<std::string> keys;
  for (const auto& f : free) keys.push_back(f.key);
  std::vector<double> sensitivities;
  analyse(result.fitted, keys, options.scales, &sensitivities, &result.combinations);
  for (int k = 0; k < n; ++k) {
    ParameterEstimate e;
    e.key = free[k].key;
    e.start = origin[k];
    e.fitted = worldParam(result.fitted, free[k].key);
    e.lower = free[k].lower;
    e.upper = free[k].upper;
    e.sensitivity = sensitivities[k];
    e.at_bound = std::abs(best_x[k] - lower[k]) < 1e-3 || std::abs(best_x[k] - upper[k]) < 1e-3;
    result.parameters.push_back(e);
  }
  result.evaluations = evaluations_ - evaluations_before;
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return result;
}

std::vector<FreeParameter> defaultFreeParameters(const WorldParams& start) {
  std::vector<FreeParameter> out;
  for (const char* cls : {"body", "fin"}) {
    for (const auto& name : fluidCoefficientNames()) {
      const std::string key = std::string(cls) + "." + name;
      const double v = worldParam(start, key);
      if (v > 0.0) out.push_back({key, v / 3.0, v * 3.0});
    }
  }
  return out;
}

namespace {
// The bounds of a bare key: a relative parameter within a factor of 3 of its start (a servo's gain
// within 30 % and its valid range), a servo zero within kServoZeroSpan, the current within 0.1 m/s.
FreeParameter defaultBounds(const std::string& key, double v) {
  if (key.rfind("zero_joint", 0) == 0) {
    return {key, std::max(-kMaxServoZero, v - kServoZeroSpan), std::min(kMaxServoZero, v + kServoZeroSpan)};
  }
  if (key.rfind("wind_", 0) == 0) return {key, v - 0.1, v + 0.1};
  if (key.rfind("gain_joint", 0) == 0) return {key, std::max(kMinServoGain, v / 1.3), std::min(kMaxServoGain, v * 1.3)};
  return {key, v / 3.0, v * 3.0};
}
}  // namespace

std::vector<FreeParameter> servoZeroFreeParameters(const WorldParams& start) {
  std::vector<FreeParameter> out;
  for (int i = 0; i < kNumJoints; ++i) out.push_back(defaultBounds("zero_" + jointNames()[i], start.servo_zero[i]));
  return out;
}

std::vector<FreeParameter> parseFreeParameters(const std::vector<std::string>& specs, const WorldParams& start) {
  std::vector<FreeParameter> out;
  for (const std::string& spec : specs) {
    std::vector<std::string> parts;
    std::stringstream s(spec);
    for (std::string item; std::getline(s, item, ':');) parts.push_back(item);
    if (parts.size() != 1 && parts.size() != 3) {
      throw std::invalid_argument("free parameter '" + spec + "': expected key or key:lower:upper");
    }
    const double v = worldParam(start, parts[0]);  // names an unknown key
    const bool absolute = absoluteFitUnit(parts[0]) > 0.0;
    FreeParameter f = defaultBounds(parts[0], v);
    if (parts.size() == 3) {
      try {
        std::size_t used = 0;
        f.lower = std::stod(parts[1], &used);
        if (used != parts[1].size()) throw std::invalid_argument("trailing");
        f.upper = std::stod(parts[2], &used);
        if (used != parts[2].size()) throw std::invalid_argument("trailing");
      } catch (const std::exception&) {
        throw std::invalid_argument("free parameter '" + spec + "': bounds are not numbers");
      }
    }
    if (!absolute && !(v > 0.0)) {
      throw std::invalid_argument("free parameter " + f.key + " is " + fmt(v) +
                                  " in the start model: it is fitted as a relative change and needs a positive start");
    }
    if (!((absolute || f.lower > 0.0) && f.lower <= v && v <= f.upper && f.lower < f.upper)) {
      throw std::invalid_argument("free parameter '" + spec + "': need " + (absolute ? "" : "0 < ") + "lower <= start (" +
                                  fmt(v) + ") <= upper");
    }
    // A bound the world refuses would fail every replay of the fit instead of this entry.
    for (double b : {f.lower, f.upper}) {
      WorldParams probe = start;
      setWorldParam(&probe, f.key, b);
      try {
        probe.validate();
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("free parameter '" + spec + "': bound " + fmt(b) + " is out of range (" + e.what() + ")");
      }
    }
    out.push_back(f);
  }
  return out;
}

double combinationRelativeError(const ParameterCombination& c, const WorldParams& a, const WorldParams& b) {
  double log_ratio = 0.0;
  for (const auto& [key, w] : c.weights) log_ratio += w * fitCoordinate(key, worldParam(b, key), worldParam(a, key));
  return std::exp(log_ratio) - 1.0;
}

std::string formatFitReport(const FitResult& r) {
  std::ostringstream o;
  o << std::fixed;
  o << "System identification report\n";
  o << "optimiser: " << r.optimiser << ", " << r.evaluations << " evaluations (each a replay of every recording), "
    << std::setprecision(1) << r.wall_seconds << " s wall-clock\n";
  o << "command delay: " << r.fitted.command_delay_ticks << " ticks";
  if (r.delay_costs.size() > 1) {
    o << " (candidates:";
    for (const auto& [d, c] : r.delay_costs) o << " " << d << " -> cost " << fmt(c);
    o << ")";
  }
  o << "\n\nTrajectory error, start model -> fitted model\n";
  o << "recording | rms position (m) | rms heading (rad) | mean velocity error (m/s) | mean speed error (m/s) | "
       "tracked speed (m/s)\n";
  auto row = [&](const std::string& name, const TrajectoryErrorSummary& a, const TrajectoryErrorSummary& b) {
    o << std::setprecision(4) << name << " | " << a.rms_position << " -> " << b.rms_position << " | " << a.rms_heading
      << " -> " << b.rms_heading << " | " << a.mean_velocity_error << " -> " << b.mean_velocity_error << " | "
      << a.mean_speed_error << " -> " << b.mean_speed_error << " | " << b.mean_tracked_speed << "\n";
  };
  for (std::size_t i = 0; i < r.recording_names.size() && i < r.per_recording_start.size(); ++i) {
    row(r.recording_names[i], r.per_recording_start[i], r.per_recording_fitted[i]);
  }
  row("all", r.error_start, r.error_fitted);
  o << std::setprecision(6) << "cost (mean Huber loss of scaled residuals): " << r.cost_start << " -> " << r.cost_fitted
    << "\n\nParameters (sensitivity: RMS change of the scaled residuals for +10 % of that parameter alone;\n"
       "for a servo zero (rad) or the current (m/s), for +0.01 of it)\n";
  o << "parameter | start | fitted | change | bounds | sensitivity\n";
  for (const auto& p : r.parameters) {
    o << p.key << " | " << fmt(p.start, 5) << " | " << fmt(p.fitted, 5) << " | ";
    if (absoluteFitUnit(p.key) > 0.0) {
      o << std::showpos << std::setprecision(4) << p.fitted - p.start << std::noshowpos;
    } else {
      o << std::setprecision(1) << 100.0 * (p.fitted / p.start - 1.0) << " %";
    }
    o << " | [" << fmt(p.lower, 4) << ", " << fmt(p.upper, 4) << "]"
      << (p.at_bound ? " AT BOUND" : "") << " | " << std::setprecision(4) << p.sensitivity << "\n";
  }
  o << "\nCombinations (singular vectors of the Jacobian in log-parameter space; a combination is the product\n"
       "of the parameters raised to these weights; a servo zero or the current enters as its change in units\n"
       "of 0.01 times ln 1.1, so one unit of it weighs as 10 % of a relative parameter). Identifiable: sensitivity >= "
    << fmt(kIdentifiableRatio) << " x the strongest.\n";
  for (const auto& c : r.combinations) {
    o << (c.identifiable ? "identifiable   " : "NOT SEPARABLE  ") << std::setprecision(5) << c.sensitivity << " :";
    for (const auto& [key, w] : c.weights) o << " " << key << "^" << std::showpos << std::setprecision(2) << w << std::noshowpos;
    o << "\n";
  }
  return o.str();
}

}  // namespace asc_fish
