// FishSim: loading errors, stepping, swimming direction and speed, energy accounting, divergence.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <regex>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/cpg/travelling_wave.h"

using namespace asc_fish;

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Swims `gait` for `seconds`; returns the final state (fails the test on divergence).
FishState swim(FishSim& sim, const TravellingWave& gait, double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / sim.controlPeriod()));
  for (int k = 0; k < steps; ++k) {
    const StepStatus st = sim.step(gait.at(sim.time()));
    EXPECT_TRUE(st.ok) << st.message << " at t=" << sim.time();
    if (!st.ok) break;
  }
  return sim.observe();
}

}  // namespace

TEST(FishSimLoad, MissingFileIsAClearError) {
  try {
    FishSim sim("/nonexistent/dir/fish.xml");
    FAIL() << "no exception";
  } catch (const ModelError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/nonexistent/dir/fish.xml"), std::string::npos) << what;
    EXPECT_NE(what.find("not found"), std::string::npos) << what;
  }
}

TEST(FishSimLoad, MalformedXmlIsAClearError) {
  try {
    FishSim::fromXmlString("<mujoco><worldbody><body name='head'></worldbody></mujoco>");
    FAIL() << "no exception";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("XML"), std::string::npos) << e.what();
  }
}

TEST(FishSimLoad, MalformedFileNamesThePathAndKeepsMujocosMessage) {
  const std::string path = ::testing::TempDir() + "asc_fish_malformed.xml";
  std::ofstream(path) << "<mujoco><worldbody><body name='head'></worldbody>";
  try {
    FishSim sim(path);
    FAIL() << "no exception";
  } catch (const ModelError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("XML"), std::string::npos) << what;
  }
}

TEST(FishSimLoad, ModelWithoutTheFishJointsIsRefusedByName) {
  std::string xml = readFile(defaultModelPath());
  xml = std::regex_replace(xml, std::regex("name=\"joint3\""), "name=\"elbow\"");
  xml = std::regex_replace(xml, std::regex("joint=\"joint3\""), "joint=\"elbow\"");
  try {
    FishSim::fromXmlString(xml);
    FAIL() << "no exception";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("joint3"), std::string::npos) << e.what();
  }
}

TEST(FishSimLoad, ControlPeriodMustBeAMultipleOfTheTimestep) {
  EXPECT_THROW(FishSim(defaultModelPath(), FishSimOptions{0.021}), std::invalid_argument);
  EXPECT_THROW(FishSim(defaultModelPath(), FishSimOptions{-0.02}), std::invalid_argument);
  EXPECT_THROW(FishSim(defaultModelPath(), FishSimOptions{std::nan("")}), std::invalid_argument);
  FishSim sim(defaultModelPath(), FishSimOptions{0.04});
  EXPECT_EQ(sim.substeps(), 10);
}

TEST(FishSim, ResetPlacesTheFishAtRest) {
  FishSim sim(defaultModelPath());
  swim(sim, handGait(), 1.0);
  sim.reset(Pose2D{1.0, -2.0, 0.5});
  const FishState s = sim.observe();
  EXPECT_DOUBLE_EQ(s.time, 0.0);
  EXPECT_DOUBLE_EQ(s.pose.x, 1.0);
  EXPECT_DOUBLE_EQ(s.pose.y, -2.0);
  EXPECT_DOUBLE_EQ(s.pose.yaw, 0.5);
  EXPECT_DOUBLE_EQ(s.energy, 0.0);
  EXPECT_TRUE(s.q.isZero());
  EXPECT_TRUE(s.dq.isZero());
  // The tail trails behind the nose along the heading.
  const auto links = sim.linkPoses();
  EXPECT_NEAR(links[4].x, 1.0 - std::cos(0.5) * 0.477, 1e-9);
  EXPECT_NEAR(links[4].y, -2.0 - std::sin(0.5) * 0.477, 1e-9);
}

TEST(FishSim, HandGaitSwimsHeadFirstAtTheCalibratedSpeed) {
  FishSim sim(defaultModelPath());
  const double seconds = 30.0;
  const FishState s = swim(sim, handGait(), seconds);
  const double speed = s.pose.x / seconds;
  EXPECT_NEAR(speed, 0.19, 0.02) << "calibration (README) lost";
  EXPECT_GT(s.pose.x, 4.0) << "head first, along +x";
  EXPECT_LT(std::abs(s.pose.y), 0.1 * s.pose.x) << "roughly straight";
}

TEST(FishSim, WaveTravellingTailToHeadDoesNotDriveItForward) {
  FishSim sim(defaultModelPath());
  TravellingWave reversed = handGait();
  reversed.phase_lag = -reversed.phase_lag;
  const FishState s = swim(sim, reversed, 20.0);
  EXPECT_LT(s.pose.x, 0.0) << "a head-ward wave must not give forward thrust";
}

TEST(FishSim, StandingWaveGivesLittleThrust) {
  // All joints in phase: no travelling wave, so no sustained swimming in either direction.
  FishSim forward(defaultModelPath());
  const double forward_x = swim(forward, handGait(), 20.0).pose.x;
  FishSim sim(defaultModelPath());
  TravellingWave standing = handGait();
  standing.phase_lag = 0.0;
  const FishState s = swim(sim, standing, 20.0);
  EXPECT_LT(std::hypot(s.pose.x, s.pose.y), 0.25 * forward_x);
}

TEST(FishSim, SixtySecondsOfSwimmingStayFinite) {
  FishSim sim(defaultModelPath());
  TravellingWave vigorous = handGait();
  vigorous.frequency_hz = 2.5;
  vigorous.amplitude << 0.4, 0.6, 0.7, 0.35;
  const FishState s = swim(sim, vigorous, 60.0);
  EXPECT_TRUE(std::isfinite(s.pose.x) && std::isfinite(s.pose.y) && std::isfinite(s.energy));
  EXPECT_TRUE(s.q.allFinite() && s.dq.allFinite() && s.tau.allFinite());
  EXPECT_LE(s.q.cwiseAbs().maxCoeff(), kJointLimit + 0.02) << "joint limits hold";
}

TEST(FishSim, EnergyIsZeroWhenServosHoldStillAndGrowsWhenSwimming) {
  FishSim sim(defaultModelPath());
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(sim.step(JointVector::Zero()).ok);
  EXPECT_DOUBLE_EQ(sim.energy(), 0.0);
  double last = 0.0;
  for (int k = 0; k < 500; ++k) {
    ASSERT_TRUE(sim.step(handGait().at(sim.time())).ok);
    EXPECT_GE(sim.energy(), last);
    last = sim.energy();
  }
  EXPECT_GT(last, 0.1);
  // Energy is the integral of sum_j |tau_j * dq_j|: with one physics step per control period the
  // increment is exactly that power, at the step's end state, times the timestep.
  FishSim fine(defaultModelPath(), FishSimOptions{0.004});
  for (int k = 0; k < 300; ++k) {
    const double e0 = fine.energy();
    ASSERT_TRUE(fine.step(handGait().at(fine.time())).ok);
    const FishState s = fine.observe();
    EXPECT_NEAR(fine.energy() - e0, s.tau.cwiseProduct(s.dq).cwiseAbs().sum() * 0.004, 1e-15);
  }
  EXPECT_GT(fine.energy(), 0.01);
}

TEST(FishSim, CommandsAreClampedToTheJointLimits) {
  FishSim sim(defaultModelPath());
  JointVector cmd;
  cmd << 5.0, -5.0, 5.0, -5.0;
  for (int k = 0; k < 250; ++k) ASSERT_TRUE(sim.step(cmd).ok);
  EXPECT_LE(sim.observe().q.cwiseAbs().maxCoeff(), kJointLimit + 0.02);
  for (int i = 0; i < kNumJoints; ++i) EXPECT_LE(std::abs(sim.data()->ctrl[i]), kJointLimit + 1e-9);
}

TEST(FishSim, NonFiniteCommandIsReportedNotApplied) {
  FishSim sim(defaultModelPath());
  JointVector cmd = JointVector::Zero();
  cmd[2] = std::nan("");
  const StepStatus st = sim.step(cmd);
  EXPECT_FALSE(st.ok);
  EXPECT_NE(st.message.find("joint3"), std::string::npos) << st.message;
  EXPECT_DOUBLE_EQ(sim.time(), 0.0);
}

int g_mujoco_warnings = 0;

TEST(FishSim, DivergenceIsReportedToTheCaller) {
  // MuJoCo warns through a global hook (and would write MUJOCO_LOG.TXT): count the warnings instead.
  g_mujoco_warnings = 0;
  mju_user_warning = [](const char*) { ++g_mujoco_warnings; };
  // An absurdly stiff servo with explicit Euler and a long step blows up.
  std::string xml = readFile(defaultModelPath());
  xml = std::regex_replace(xml, std::regex("kp=\"4\""), "kp=\"1e9\"");
  xml = std::regex_replace(xml, std::regex("integrator=\"implicit\""), "integrator=\"Euler\"");
  xml = std::regex_replace(xml, std::regex("timestep=\"0.004\""), "timestep=\"0.02\"");
  FishSim sim = FishSim::fromXmlString(xml);
  JointVector cmd;
  cmd << 0.8, -0.8, 0.8, -0.8;
  bool diverged = false;
  for (int k = 0; k < 500 && !diverged; ++k) {
    const StepStatus st = sim.step(k % 2 ? cmd : JointVector(-cmd));
    diverged = !st.ok;
    if (diverged) {
      EXPECT_FALSE(st.message.empty());
    }
  }
  mju_user_warning = nullptr;
  EXPECT_TRUE(diverged);
  EXPECT_GT(g_mujoco_warnings, 0);
}

TEST(FishSim, CopiesAreIndependentAndDeterministic) {
  FishSim a(defaultModelPath());
  swim(a, handGait(), 2.0);
  FishSim b(a);
  const FishState sa = swim(a, handGait(), 3.0);
  const FishState sb = swim(b, handGait(), 3.0);
  EXPECT_EQ(sa.pose.x, sb.pose.x);
  EXPECT_EQ(sa.pose.yaw, sb.pose.yaw);
  EXPECT_EQ(sa.energy, sb.energy);
}

TEST(FishSimServoZero, EachServoHoldsItsCommandPlusItsOffset) {
  FishSimOptions o;
  o.servo_zero_offsets << 0.05, 0.0, -0.03, 0.0;
  FishSim off(defaultModelPath(), o);
  FishSim nominal(defaultModelPath());
  for (int k = 0; k < 150; ++k) {  // 3 s at rest: the position servos settle
    ASSERT_TRUE(off.step(JointVector::Zero()).ok);
    ASSERT_TRUE(nominal.step(JointVector::Zero()).ok);
  }
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_NEAR(off.observe().q[i], o.servo_zero_offsets[i], 0.005) << jointNames()[i];
    EXPECT_NEAR(nominal.observe().q[i], 0.0, 1e-9) << jointNames()[i];
  }
  // A copy is the same miscalibrated fish.
  FishSim copy(off);
  ASSERT_TRUE(copy.step(JointVector::Zero()).ok);
  EXPECT_NEAR(copy.observe().q[0], 0.05, 0.005);
}

TEST(FishSimServoZero, AnOffsetSteersTheHandGaitAway) {
  FishSimOptions o;
  o.servo_zero_offsets << 0.05, 0.0, 0.0, 0.0;
  FishSim off(defaultModelPath(), o);
  FishSim nominal(defaultModelPath());
  const double yaw_off = swim(off, handGait(), 10.0).pose.yaw;
  const double yaw_nominal = swim(nominal, handGait(), 10.0).pose.yaw;
  EXPECT_GT(std::abs(yaw_off - yaw_nominal), 0.1) << "a 0.05 rad zero offset turns the fish";
}

TEST(FishSimServoZero, ABadOffsetIsRefusedNamingTheServo) {
  for (double bad : {std::nan(""), 1.0, -kJointLimit - 0.01}) {
    FishSimOptions o;
    o.servo_zero_offsets[2] = bad;
    try {
      FishSim sim(defaultModelPath(), o);
      FAIL() << "offset " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("servo_zero_offsets[2] (joint3)"), std::string::npos) << e.what();
    }
  }
}

TEST(FishSimWalls, TheNoseStopsAtTheWallItSwimsInto) {
  FishSimOptions o;
  o.walls = TankWalls{-1.0, 0.3, -1.0, 1.0};
  FishSim tank(defaultModelPath(), o);
  FishSim open(defaultModelPath());
  double max_x = -1e9;
  for (int k = 0; k < 400; ++k) {  // 8 s of the hand gait, heading +x: about 1.5 m of open water
    ASSERT_TRUE(tank.step(handGait().at(tank.time())).ok);
    ASSERT_TRUE(open.step(handGait().at(open.time())).ok);
    const FishState s = tank.observe();
    max_x = std::max(max_x, s.pose.x);
    EXPECT_LE(s.pose.x, 0.3) << "the nose passed the wall at t=" << s.time;
    if (s.pose.x == 0.3) {
      EXPECT_LE(s.vx_world, 0.0) << "still moving into the wall at t=" << s.time;
    }
  }
  EXPECT_GT(open.observe().pose.x, 1.0) << "the gait does swim past where the wall is";
  EXPECT_GT(max_x, 0.29) << "the fish reached the wall";
  EXPECT_GT(tank.wallContacts(), 10);
  EXPECT_EQ(open.wallContacts(), 0);
  EXPECT_GT(tank.observe().pose.x, 0.0) << "it stays at the wall, pushing on it, rather than bouncing back";
}

TEST(FishSimWalls, SideWallsKeepTheNoseInAndACopyHasThem) {
  FishSimOptions o;
  o.walls = TankWalls{-5.0, 5.0, -0.2, 0.2};
  FishSim tank(defaultModelPath(), o);
  tank.reset(Pose2D{0.0, 0.0, M_PI / 2});  // heading +y
  swim(tank, handGait(), 4.0);
  FishSim copy(tank);
  for (FishSim* sim : {&tank, &copy}) {
    for (int k = 0; k < 100; ++k) {
      ASSERT_TRUE(sim->step(handGait().at(sim->time())).ok);
      EXPECT_LE(sim->observe().pose.y, 0.2);
      EXPECT_GE(sim->observe().pose.y, -0.2);
    }
    EXPECT_GT(sim->observe().pose.y, 0.15);
  }
}

TEST(FishSimWalls, AnEmptyTankIsRefused) {
  FishSimOptions o;
  o.walls = TankWalls{1.0, 0.0, -1.0, 1.0};
  EXPECT_THROW(FishSim(defaultModelPath(), o), std::invalid_argument);
}
