#pragma once
// HopfCpg: the global module's rhythm generator, four Hopf oscillators (one per joint) in a chain.
//
// Oscillator i, in polar form (x_i = r_i cos(theta_i), y_i = r_i sin(theta_i)):
//   r_i'     = g_i (A_i^2 - r_i^2) r_i,      g_i = alpha / max(A_i, a_floor)^2
//   theta_i' = 2 pi f_i + k sin(theta_{i-1} - phi_i - theta_i)          (i > 1, from the head side)
//                       + k sin(theta_{i+1} + phi_{i+1} - theta_i)      (i < 4, from the tail side)
//                       + k sin(psi + phi_1 - theta_1)                  (i = 1, from the clock)
//   psi'     = 2 pi f_1                                                  (the CPG clock, 0 at reset)
//   o_i'     = beta (offset_i - o_i)                                     (the swing centre)
//   output_i = o_i + x_i
// This is the Hopf normal form with Kuramoto phase coupling. The gain g_i makes the radius converge
// at the same rate (2 alpha) whatever the amplitude; the floor keeps A -> 0 well-posed.
// Frequencies: each oscillator keeps its own frequency and the chain couples phases. When all
// frequencies agree, the locked state has exactly the commanded lags phi_i and frequency f; when they
// differ by less than about the coupling k, the chain locks at a compromise frequency with lags
// shifted in proportion to the mismatch; beyond that the oscillators drift (a quasi-periodic gait,
// which the ES learns to avoid). So all 16 parameters act on the output.
// Parameter changes only change the targets of the ODE: the state, hence the output, is continuous,
// and it converges to the new amplitude, phase and offset in a few cycles.
// Integration: radius and offset exactly (closed form), phases by RK4 on substeps; only step(dt)
// advances it (no clock is ever read).
#include "asc_fish/core/cpg/cpg_params.h"
#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

class HopfCpg {
 public:
  struct Options {
    double convergence_rate = 4.0;        // alpha (1/s): radius error decays as exp(-2 alpha t)
    double coupling = 20.0;               // k (rad/s): phase coupling strength
    double offset_rate = 4.0;             // beta (1/s)
    double amplitude_floor = 0.05;        // a_floor (rad)
    double start_radius_fraction = 0.01;  // reset(): r_i = fraction * A_i (a fish starts at rest)
    double max_substep = 0.002;           // s, RK4 substep for the phases
  };

  explicit HopfCpg(const CpgParams& params = CpgParams());
  HopfCpg(const CpgParams& params, const Options& options);

  // Validates (CpgParamError) and keeps the state: the output stays continuous.
  void setParams(const CpgParams& params);
  const CpgParams& params() const { return params_; }
  const Options& options() const { return options_; }

  // Start of an episode: offsets at zero, radii small, phases at the commanded pattern.
  void reset();
  // Directly on the limit cycle (radius A, offsets at their targets), phases as in reset().
  void resetOnCycle();

  // The oscillators' whole state, so an episode can go on from where another one stopped (a path's
  // next segment starts in the phase, radius and offset the previous one reached).
  struct State {
    double time = 0.0;
    JointVector r = JointVector::Zero();
    JointVector theta = JointVector::Zero();
    JointVector o = JointVector::Zero();
    double psi = 0.0;
  };
  State state() const { return State{time_, r_, theta_, o_, psi_}; }
  // Throws std::invalid_argument for a non-finite entry or a radius <= 0.
  void setState(const State& state);

  // Advances by dt (s, finite, > 0; else std::invalid_argument) and returns the output.
  JointVector step(double dt);
  // The commanded joint angles now (rad), within +-kJointLimit.
  JointVector output() const;

  double time() const { return time_; }
  const JointVector& radius() const { return r_; }
  const JointVector& phase() const { return theta_; }

 private:
  using PhaseState = Eigen::Matrix<double, kNumJoints + 1, 1>;  // theta_1..4, psi
  PhaseState phaseRate(const PhaseState& s) const;
  void setStartPhases();

  CpgParams params_;
  Options options_;
  double time_ = 0.0;
  JointVector r_ = JointVector::Zero();
  JointVector theta_ = JointVector::Zero();
  JointVector o_ = JointVector::Zero();
  double psi_ = 0.0;
};

}  // namespace asc_fish
