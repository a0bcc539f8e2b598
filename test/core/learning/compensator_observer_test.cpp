// The course observation: the filtered direction of travel, so that a policy can steer on where the
// fish goes rather than on a head that yaws with every tail beat.
#include "asc_fish/core/learning/compensator_observation.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <unistd.h>
#include <string>

#include "asc_fish/core/episode/heading_feedback.h"
#include "asc_fish/core/learning/compensator.h"
#include "asc_fish/core/training/adversarial_schedule.h"
#include "asc_fish/core/training/path_controller.h"

namespace asc_fish {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The fish swims at 0.2 m/s along +x while its head yaws +-0.2 rad with a 2 s beat.
FishState swimming(double t) {
  FishState s;
  s.time = t;
  s.pose = {0.2 * t, 0.0, 0.2 * std::sin(2.0 * kPi * t / 2.0)};
  s.vx_world = 0.2;
  s.vy_world = 0.04 * std::cos(2.0 * kPi * t / 2.0);  // the head's sideways swing
  s.v_forward = 0.2;
  return s;
}

// Swimming with a steady sideways drift of the head over ground, and a CPG command that is not zero.
FishState drifting(double t) {
  FishState s = swimming(t);
  s.vy_world = 0.05;
  return s;
}

JointVector someCommand() {
  JointVector cmd;
  cmd << 0.1, -0.2, 0.3, -0.4;
  return cmd;
}

// The course term is paid on the last two entries of a `dim`-entry observation, and a config with
// that observation and a course weight is valid.
void expectCourseTermPaid(const std::string& observation, int dim, double error) {
  Eigen::VectorXd o = Eigen::VectorXd::Zero(dim);
  o[dim - 2] = std::cos(error);
  o[dim - 1] = std::sin(error);
  EXPECT_NEAR(courseShapedReward(0.1, o, 0.5), 0.1 - 0.5 * std::abs(error), 1e-12) << observation;
  CompensatorConfig cc;
  cc.observation = observation;
  cc.obs_dim = dim;
  cc.course_weight = 0.5;
  EXPECT_NO_THROW(cc.validate()) << observation;
}

TEST(CompensatorObserver, HeadingIsTheStatelessObservation) {
  CompensatorObserver o("heading");
  EXPECT_EQ(o.dim(), kCompensatorObsDim);
  const Eigen::Vector2d target(3.0, 1.0);
  for (double t : {0.0, 0.02, 0.04, 1.3}) {
    const FishState s = swimming(t);
    EXPECT_EQ(o(s, target, JointVector::Zero()), compensatorObservation(s, target, JointVector::Zero())) << t;
  }
}

TEST(CompensatorObserver, CourseErrorFollowsTheTravelNotTheSwingingHead) {
  CompensatorObserver o("course");
  ASSERT_EQ(o.dim(), kCourseObsDim);
  double worst_heading = 0.0, worst_course = 0.0;
  for (int k = 0; k <= 1000; ++k) {  // 20 s at 50 Hz
    const FishState s = swimming(0.02 * k);
    const Eigen::Vector2d target(s.pose.x + 10.0, 0.0);  // straight ahead of where it goes
    const Eigen::VectorXd v = o(s, target, JointVector::Zero());
    EXPECT_EQ(v.head(kCompensatorObsDim), compensatorObservation(s, target, JointVector::Zero()));
    if (k < 250) continue;  // after 5 s = 2 filter time constants
    worst_heading = std::max(worst_heading, std::abs(std::atan2(v[2], v[1])));
    worst_course = std::max(worst_course, std::abs(std::atan2(v[kCompensatorObsDim + 1], v[kCompensatorObsDim])));
  }
  EXPECT_NEAR(worst_heading, 0.2, 0.01);  // the head's swing
  EXPECT_LT(worst_course, 0.05);          // the filtered course: under a quarter of it
}

TEST(CompensatorObserver, CourseErrorIsSignedLikeTheHeadingError) {
  CompensatorObserver o("course");
  FishState s;
  s.vx_world = 0.2;  // travelling along +x, head pointing at +y: the course, not the head, counts
  s.pose.yaw = kPi / 2;
  const Eigen::VectorXd v = o(s, Eigen::Vector2d(1.0, 1.0), JointVector::Zero());  // 45 deg to the left
  EXPECT_NEAR(v[kCompensatorObsDim], std::cos(kPi / 4), 1e-12);
  EXPECT_NEAR(v[kCompensatorObsDim + 1], std::sin(kPi / 4), 1e-12);
  EXPECT_NEAR(o.course(), 0.0, 1e-12);
}

TEST(CompensatorObserver, TheSameTickTwiceGivesTheSameVectorAndTimeGoingBackStartsAnEpisode) {
  CompensatorObserver a("course"), fresh("course");
  const Eigen::Vector2d target(3.0, 2.0);
  for (int k = 0; k < 200; ++k) a(swimming(0.02 * k), target, JointVector::Zero());
  const FishState last = swimming(0.02 * 199);
  EXPECT_EQ(a(last, target, JointVector::Zero()), a(last, target, JointVector::Zero()));
  // A new episode (time 0 again) starts from its own state, as a new observer would.
  FishState s = swimming(0.0);
  s.vy_world = 0.1;
  EXPECT_EQ(a(s, target, JointVector::Zero()), fresh(s, target, JointVector::Zero()));
  a.reset();
  fresh.reset();
  EXPECT_EQ(a(last, target, JointVector::Zero()), fresh(last, target, JointVector::Zero()));
}

// The steer observation is the course observation without the joints and the CPG command, so a
// policy on it cannot close a loop through the servos (docs/robustness.md, task 2's delay worlds).
TEST(CompensatorObserver, SteerIsTheCourseObservationWithoutJointsOrCpgCommand) {
  EXPECT_EQ(observationDim("steer"), kSteerObsDim);
  EXPECT_EQ(observationForDim(kSteerObsDim), "steer");
  CompensatorObserver course("course"), steer("steer");
  EXPECT_EQ(steer.dim(), kSteerObsDim);
  const Eigen::Vector2d target(3.0, 1.0);
  const JointVector cmd = someCommand();
  for (int i = 0; i < 50; ++i) {
    FishState s = drifting(0.02 * i);
    s.q << 0.1 * i, 0.2, -0.3, 0.01 * i;
    s.dq << 1.0, -2.0, 3.0, 0.5 * i;
    const Eigen::VectorXd c = course(s, target, cmd);
    const Eigen::VectorXd o = steer(s, target, cmd);
    ASSERT_EQ(o.size(), kSteerObsDim);
    EXPECT_EQ(o.head(6), c.head(6));
    EXPECT_EQ(o.tail(2), c.tail(2)) << "the course filter runs as in the course observation";
    EXPECT_EQ(observationFromCourse(c, kSteerObsDim), o);
    EXPECT_EQ(observationFromCourse(c, kCompensatorObsDim), c.head(kCompensatorObsDim));
    EXPECT_EQ(observationFromCourse(c, kCourseObsDim), c);
    // Nothing of the joints or the command reaches it.
    FishState still = s;
    still.q.setZero();
    still.dq.setZero();
    CompensatorObserver other("steer");
    for (int k = 0; k <= i; ++k) {
      const FishState t = k == i ? still : drifting(0.02 * k);
      const Eigen::VectorXd v = other(t, target, JointVector::Zero());
      if (k == i) {
        EXPECT_EQ(v, o);
      }
    }
  }
  EXPECT_THROW(observationFromCourse(Eigen::VectorXd::Zero(kSteerObsDim), kSteerObsDim), std::invalid_argument);
  EXPECT_THROW(observationFromCourse(Eigen::VectorXd::Zero(kCourseObsDim), 5), std::invalid_argument);
  expectCourseTermPaid("steer", kSteerObsDim, 0.4);
}

// The track observation is what the hand course law reads: the distance and the course error. The
// heading error, the speeds and the yaw rate, which swing with the tail beat, do not reach it.
TEST(CompensatorObserver, TrackIsTheDistanceAndTheCourseErrorOnly) {
  EXPECT_EQ(observationDim("track"), kTrackObsDim);
  EXPECT_EQ(observationForDim(kTrackObsDim), "track");
  CompensatorObserver course("course"), track("track"), swung("track");
  EXPECT_EQ(track.dim(), kTrackObsDim);
  const Eigen::Vector2d target(3.0, 1.0);
  const JointVector cmd = someCommand();
  for (int i = 0; i < 50; ++i) {
    const FishState s = drifting(0.02 * i);
    const Eigen::VectorXd c = course(s, target, cmd);
    const Eigen::VectorXd o = track(s, target, cmd);
    ASSERT_EQ(o.size(), kTrackObsDim);
    EXPECT_EQ(o[0], c[0]);
    EXPECT_EQ(o.tail(2), c.tail(2)) << "the course filter runs as in the course observation";
    EXPECT_EQ(observationFromCourse(c, kTrackObsDim), o);
    // The same motion over ground with the body swinging: the heading, the body-frame speeds, the
    // yaw rate, the joints and the command all differ, the observation does not.
    FishState t = s;
    t.pose.yaw += 0.2 * std::sin(0.7 * i);
    t.v_forward = 0.5 * s.v_forward;
    t.v_lateral = 0.03 * i;
    t.yaw_rate = -0.5 + 0.1 * i;
    t.q << 0.1 * i, 0.2, -0.3, 0.01 * i;
    t.dq << 1.0, -2.0, 3.0, 0.5 * i;
    EXPECT_EQ(swung(t, target, JointVector::Constant(0.3 * i)), o) << "tick " << i;
  }
  expectCourseTermPaid("track", kTrackObsDim, -0.4);
  CompensatorConfig cc;
  cc.course_weight = 0.5;
  cc.observation = "heading";
  cc.obs_dim = kCompensatorObsDim;
  try {
    cc.validate();
    ADD_FAILURE() << "a course weight with the heading observation was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("course_weight"), std::string::npos) << e.what();
  }
}

TEST(CompensatorObserver, NamesAndSizesAreRefusedWhenUnknown) {
  EXPECT_EQ(observationDim("heading"), kCompensatorObsDim);
  EXPECT_EQ(observationDim("course"), kCourseObsDim);
  EXPECT_EQ(observationForDim(kCourseObsDim), "course");
  try {
    CompensatorObserver o("pressure");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("observation 'pressure'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(observationForDim(19), std::invalid_argument);
  FishState s;
  s.vx_world = NAN;
  CompensatorObserver o("course");
  EXPECT_THROW(o(s, Eigen::Vector2d(1.0, 0.0), JointVector::Zero()), std::invalid_argument);
}

TEST(CompensatorObserver, TheTrainConfigSetsTheSizeAndThePolicyFileCarriesIt) {
  const TrainConfig c = trainConfigFromYaml(YAML::Load("{compensator: {observation: course}}"), "test");
  EXPECT_EQ(c.compensator.observation, "course");
  EXPECT_EQ(c.compensator.obs_dim, kCourseObsDim);
  try {
    trainConfigFromYaml(YAML::Load("{compensator: {observation: sonar}}"), "test");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("observation"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sonar"), std::string::npos) << e.what();
  }
  CompensatorConfig cc = c.compensator;
  cc.act_dim = kNumJoints;
  const auto policy = makeCompensator(cc);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("asc_fish_course_policy_" + std::to_string(::getpid()) + ".bin")).string();
  policy->save(path);
  const auto loaded = loadPolicyCompensator(path);
  std::filesystem::remove(path);
  EXPECT_EQ(loaded->config().observation, "course");
  EXPECT_EQ(loaded->config().obs_dim, kCourseObsDim);
  const Eigen::VectorXd obs = Eigen::VectorXd::Constant(kCourseObsDim, 0.1);
  EXPECT_EQ(loaded->act(obs, true), policy->act(obs, true));
}

TEST(CourseShapedReward, SubtractsTheWeightedAbsoluteCourseErrorAndRefusesOtherSizes) {
  Eigen::VectorXd o = Eigen::VectorXd::Zero(kCourseObsDim);
  o[kCompensatorObsDim] = std::cos(-0.3);
  o[kCompensatorObsDim + 1] = std::sin(-0.3);
  EXPECT_NEAR(courseShapedReward(0.1, o, 0.5), 0.1 - 0.15, 1e-12);
  EXPECT_EQ(courseShapedReward(0.1, o, 0.0), 0.1);
  EXPECT_EQ(courseShapedReward(0.1, Eigen::VectorXd::Zero(kCompensatorObsDim), 0.0), 0.1);  // the paper's reward
  EXPECT_THROW(courseShapedReward(0.1, Eigen::VectorXd::Zero(kCompensatorObsDim), 0.5), std::invalid_argument);
  EXPECT_THROW(courseShapedReward(0.1, o, -1.0), std::invalid_argument);
  CompensatorConfig c;
  c.course_weight = 0.5;  // with the heading observation there is no course to pay for
  try {
    c.validate();
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("course_weight"), std::string::npos) << e.what();
  }
  c.observation = "course";
  EXPECT_NO_THROW(c.validate());
}

TEST(CourseFeedback, SteersTowardsTheTargetOnTheCourseWithinItsLimit) {
  FishState s;
  s.vx_world = 0.2;      // travelling along +x
  s.pose.yaw = -0.3;     // the head swung to the right: a heading law would steer left harder
  CourseFeedback law(0.1, 0.02);
  // Target 0.1 rad to the left of the course: -0.01 on every joint (negative turns the fish left).
  const JointVector u = law(s, Eigen::Vector2d(10.0 * std::cos(0.1), 10.0 * std::sin(0.1)), JointVector::Zero());
  for (int j = 0; j < kNumJoints; ++j) EXPECT_NEAR(u[j], -0.01, 1e-9);
  CourseFeedback strong(10.0, 0.02);
  EXPECT_NEAR(strong(s, Eigen::Vector2d(0.0, -5.0), JointVector::Zero())[0], 0.02, 1e-12);  // clamped
  EXPECT_THROW(CourseFeedback(-1.0, 0.02), std::invalid_argument);
}

}  // namespace
}  // namespace asc_fish

namespace asc_fish {
namespace {

// The fish's left-right mirror (y -> -y): a state and its command mirrored.
FishState mirrored(FishState s) {
  s.pose = {s.pose.x, -s.pose.y, -s.pose.yaw};
  s.vy_world = -s.vy_world;
  s.yaw_rate = -s.yaw_rate;
  s.v_lateral = -s.v_lateral;
  s.q = -s.q;
  s.dq = -s.dq;
  s.tau = -s.tau;
  return s;
}

// mirrorSigns is the mirror of what each observation is built from: a stream of states and its
// mirror image give observations that differ by exactly those signs, tick by tick (the course
// filter included), for every observation.
TEST(MirrorSigns, AreTheSignsOfTheMirroredFishsObservation) {
  for (const std::string observation : {"heading", "course", "steer", "track"}) {
    const std::vector<double> signs = mirrorSigns(observation);
    ASSERT_EQ(static_cast<int>(signs.size()), observationDim(observation)) << observation;
    const Eigen::Map<const Eigen::VectorXd> m(signs.data(), static_cast<Eigen::Index>(signs.size()));
    CompensatorObserver plain(observation), mirror(observation);
    const Eigen::Vector2d target(3.0, 1.0), target_m(3.0, -1.0);
    int flips = 0;
    for (int k = 0; k < 100; ++k) {
      FishState s = drifting(0.02 * k);
      s.yaw_rate = 0.3 * std::cos(0.1 * k);
      s.v_lateral = 0.02;
      s.q << 0.1, -0.05, 0.2, 0.01 * k;
      s.dq << 1.0, 2.0, -3.0, 0.5;
      const JointVector cmd = someCommand();
      const Eigen::VectorXd o = plain(s, target, cmd);
      const Eigen::VectorXd om = mirror(mirrored(s), target_m, -cmd);
      ASSERT_TRUE(om.isApprox(m.cwiseProduct(o), 1e-12)) << observation << " tick " << k << "\n"
                                                          << o.transpose() << "\n" << om.transpose();
      for (Eigen::Index i = 0; i < o.size(); ++i) flips += m[i] < 0 && std::abs(o[i]) > 1e-3;
    }
    EXPECT_GT(flips, 0) << observation << ": no flipped entry was ever non-zero";
  }
  EXPECT_THROW(mirrorSigns("sonar"), std::invalid_argument);
}

// coursePrior is the hand course law inside the actor: K_l tanh(prior . o) has CourseFeedback's
// sign on every tick, equals it within 1 % of K_l where the law is far from its limit, and both
// saturate at K_l; for every observation that holds the course error, one weight -G / K_l.
TEST(CoursePrior, IsTheCourseLawBeforeTheSquash) {
  const double gain = 0.1, k_l = 0.02;
  for (const std::string observation : {"course", "steer", "track"}) {
    const std::vector<double> prior = coursePrior(observation, gain, k_l);
    ASSERT_EQ(static_cast<int>(prior.size()), observationDim(observation));
    EXPECT_EQ(std::count(prior.begin(), prior.end(), 0.0), static_cast<long>(prior.size()) - 1) << observation;
    EXPECT_DOUBLE_EQ(prior.back(), -gain / k_l) << observation;  // the sine of the course error is last
    const Eigen::Map<const Eigen::VectorXd> w(prior.data(), static_cast<Eigen::Index>(prior.size()));
    int linear = 0, saturated = 0;
    for (int j = -100; j <= 100; ++j) {  // bearings 0 to +-45 deg off the drift's course, and near it
      const double y = 0.03 * j;
      CompensatorObserver observe(observation);
      CourseFeedback law(gain, k_l);
      const Eigen::Vector2d target(3.0, y);
      for (int k = 0; k < 200; ++k) {
        const FishState s = drifting(0.02 * k);
        const double u_prior = k_l * std::tanh(w.dot(observe(s, target, someCommand())));
        const double u_law = law(s, target, someCommand())[0];
        if (std::abs(u_law) > 1e-9) {
          EXPECT_EQ(u_prior > 0, u_law > 0) << observation << " y " << y << " tick " << k;
        }
        if (std::abs(u_law) < 0.1 * k_l) {
          EXPECT_NEAR(u_prior, u_law, 0.01 * k_l) << observation << " y " << y << " tick " << k;
          ++linear;
        }
        if (std::abs(u_law) >= k_l) {
          EXPECT_GT(std::abs(u_prior), 0.75 * k_l) << observation << " y " << y << " tick " << k;  // about tanh(1)
          ++saturated;
        }
      }
    }
    EXPECT_GT(linear, 0) << observation;
    EXPECT_GT(saturated, 0) << observation;
  }
  EXPECT_THROW(coursePrior("heading", gain, k_l), std::invalid_argument);  // no course error in it
  EXPECT_THROW(coursePrior("track", -0.1, k_l), std::invalid_argument);
  EXPECT_THROW(coursePrior("track", gain, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace asc_fish
