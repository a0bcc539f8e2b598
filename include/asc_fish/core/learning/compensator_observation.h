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
// The "course" observation (kCourseObsDim = 20) appends
//   18, 19 cos, sin of the course error = bearing to the target - the course, the direction of the
//          head's velocity over ground low-pass filtered over kCourseFilterTau.
// Why: the head yaws +-10 deg with the tail beat, so the heading error swings with it, and a
// stateless policy cannot average it away; the course is where the fish goes, also in a current
// (docs/robustness.md: a proportional law on the course error reaches every world of task 1's grid,
// the same law on the heading error 61-83 %).
// The "steer" observation (kSteerObsDim = 8) is the course observation without the joint states and
// the CPG command: entries 0..5 and the course error's cos, sin. Why: a policy that sees the joints
// can close a loop through the servos, and with a servo delay of one or two ticks (20-40 ms) that
// loop chatters at K_l = 0.1 (task 2's learnt controllers: 496 J/m in the grid's delay worlds against
// 6.8 J/m nominal, docs/robustness.md); steering needs only the fish's motion over ground.
// The "track" observation (kTrackObsDim = 3) is the distance and the course error's cos, sin
// (entries 0, 18, 19 of the course observation): what the hand course law reads. Why: the heading
// error, the lateral speed and the yaw rate swing with the tail beat, and a policy that follows them
// adds their swing to the wave (steer finals: +7 to +45 % nominal energy) and passes their noise to
// the servos; the filtered course does not swing.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

constexpr int kCompensatorObsDim = 18;
constexpr double kObsDistanceScale = 4.0;        // m
constexpr double kObsSpeedScale = 0.2;           // m/s
constexpr double kObsYawRateScale = 2.0;         // rad/s
constexpr double kObsJointVelocityScale = 10.0;  // rad/s
constexpr int kCourseObsDim = kCompensatorObsDim + 2;
constexpr int kSteerObsDim = 8;
constexpr int kTrackObsDim = 3;
constexpr double kCourseFilterTau = 2.5;         // s: longer than a tail beat (2-4.5 s here)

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

// "heading" -> kCompensatorObsDim, "course" -> kCourseObsDim, "steer" -> kSteerObsDim, "track" ->
// kTrackObsDim; anything
// else throws std::invalid_argument naming it. A policy file's obs_dim names its observation the
// other way.
int observationDim(const std::string& observation);
std::string observationForDim(int obs_dim);
// The observation of obs_dim entries (one of the four) taken from a course observation: what a
// stream that builds the course observation once (the sac_compensator node, whose policies may
// differ by path segment) hands each policy. Throws std::invalid_argument for other sizes.
Eigen::VectorXd observationFromCourse(const Eigen::VectorXd& course_observation, int obs_dim);

// The signs of `observation`'s entries under the fish's left-right mirror (y -> -y: headings,
// lateral speed, yaw rate, joint angles, velocities and commands change sign, distances, forward
// speed and cosines do not), for CompensatorConfig::mirror. The fish's actions, joint offsets, all
// change sign. Throws std::invalid_argument for an unknown observation, naming it.
std::vector<double> mirrorSigns(const std::string& observation);

// CompensatorConfig::prior for the hand course law u = -gain * course error (rad of joint offset
// per rad of error, CourseFeedback in heading_feedback.h) under K_l = action_scale: the weight
// -gain / action_scale on the sine of the course error, 0 elsewhere, so K_l * tanh(prior . o) is
// the law for small errors and saturates at K_l. Throws std::invalid_argument for an observation
// without the course error ("heading"), a gain that is negative or not finite, or a scale not > 0.
std::vector<double> coursePrior(const std::string& observation, double gain, double action_scale);

// Builds one episode stream's observations ("heading": compensatorObservation(); "course": the same
// plus the filtered course error). It has state (the course filter): one observer per stream of
// ticks. A state whose time is not after the last one's does not move the filter (so asking twice
// for the observation of one tick gives the same vector); a time before the last one's starts a new
// episode, as does reset().
class CompensatorObserver {
 public:
  explicit CompensatorObserver(const std::string& observation = "heading");
  Eigen::VectorXd operator()(const FishState& s, const Eigen::Vector2d& target, const JointVector& cpg_command);
  void reset() { started_ = false; }
  int dim() const { return dim_; }
  // The filtered course (rad) after the last call.
  double course() const;

 private:
  int dim_;
  bool course_;
  bool started_ = false;
  double last_time_ = 0.0, vx_ = 0.0, vy_ = 0.0, yaw_ = 0.0;
};

// The compensator's learning reward with the course term: `reward` (eq. 7) - weight * |course error|
// of a course, steer or track observation (kCourseObsDim, kSteerObsDim or kTrackObsDim entries, the
// error the last two). Why: eq. 7 pays cos(theta_e) * v, which is flat
// at theta_e = 0, so a 5 deg error costs 0.4 % of it and the SAC never learns to steer it away
// (docs/robustness.md); the absolute error is linear there. Throws std::invalid_argument for a
// vector of another size or a negative weight.
double courseShapedReward(double reward, const Eigen::VectorXd& course_observation, double weight);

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
