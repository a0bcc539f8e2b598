#pragma once
// What the compensator sees and what it is paid. The trainer (in process) and the sac_compensator
// node both build the policy's input with compensatorObservation(), so what is trained is what runs.
//
// The observation (kCompensatorObsDim = 18 entries), each scaled to be of order one:
//   0      distance to the target / kObsDistanceScale (4 m, task 1's distance)
//   1, 2   cos, sin of the heading error theta_e = bearing to the target - heading, in (-pi, pi]
//   3      forward speed of the head / kObsSpeedScale (0.2 m/s, about the gait's speed)
//   4      lateral speed of the head (left positive) / kObsSpeedScale
//   5      yaw rate / kObsYawRateScale (2 rad/s)
//   6..9   joint angles q / kJointLimit
//   10..13 joint velocities dq / kObsJointVelocityScale (10 rad/s)
//   14..17 the CPG's command for this tick / kJointLimit
#include <Eigen/Core>
#include <string>

#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

constexpr int kCompensatorObsDim = 18;
constexpr double kObsDistanceScale = 4.0;        // m
constexpr double kObsSpeedScale = 0.2;           // m/s
constexpr double kObsYawRateScale = 2.0;         // rad/s
constexpr double kObsJointVelocityScale = 10.0;  // rad/s

// Heading error theta_e: the angle from the fish's heading to the direction of the target, in
// (-pi, pi]; 0 when the target is straight ahead, positive when it is to the left. At the target
// itself (distance 0) it is 0.
double headingError(const Pose2D& pose, const Eigen::Vector2d& target);

// Empty when every input the observation reads is finite, else the name of the first one that is
// not (e.g. "state.q[2]").
std::string firstNonFiniteInput(const FishState& s, const Eigen::Vector2d& target,
                                const JointVector& cpg_command);

// The observation above. Throws std::invalid_argument naming the field when an input it reads is
// not finite, so a NaN never reaches the policy.
Eigen::VectorXd compensatorObservation(const FishState& s, const Eigen::Vector2d& target,
                                       const JointVector& cpg_command);

// The paper's reward (eq. 7) for one control tick: cos(theta_e) * min(v_m, v_o) - beta * P, with
// v_m the head's speed over ground (m/s), v_o the cap (the ES-optimised gait's speed) and
// P = sum_j |tau_j * dq_j| the servo power (W). Throws std::invalid_argument for non-finite inputs
// or a negative v_cap or beta.
double compensatorReward(const FishState& s, const Eigen::Vector2d& target, double v_cap,
                         double beta);
// The same with the tick's mean power given (W): what the in-process trainer's Task uses, from the
// simulator's energy integral (/fish/energy's `power`), rather than the power at this instant.
double compensatorReward(const FishState& s, const Eigen::Vector2d& target, double v_cap, double beta,
                         double power);

}  // namespace asc_fish
