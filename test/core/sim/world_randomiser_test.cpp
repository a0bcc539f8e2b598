// WorldRandomiser: episode worlds from (seed, index) alone, inside their ranges, refusals naming the
// key, and the off switch.
#include "asc_fish/core/sim/world_randomiser.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "asc_fish/core/sim/fish_sim.h"

namespace asc_fish {
namespace {

RandomisationConfig shipped() { return loadRandomisationConfig(defaultRandomisationConfigPath()); }

std::string refusal(const std::string& yaml) {
  try {
    randomisationConfigFromYaml(YAML::Load(yaml), "test.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

bool sameWorld(const EpisodeWorld& a, const EpisodeWorld& b) { return describe(a) == describe(b) && a.noise_seed == b.noise_seed; }

TEST(WorldRandomiser, ShippedConfigLoadsWithTheGoalRanges) {
  const RandomisationConfig c = shipped();
  EXPECT_TRUE(c.enabled);
  EXPECT_DOUBLE_EQ(c.kp_scale.lo, 0.75);
  EXPECT_DOUBLE_EQ(c.kp_scale.hi, 1.25);
  EXPECT_DOUBLE_EQ(c.current_speed.hi, 0.03);
  EXPECT_EQ(c.delay_lo, 0);
  EXPECT_EQ(c.delay_hi, 2);
  EXPECT_GT(c.observation_noise.heading, 0.0);
}

TEST(WorldRandomiser, SameSeedAndIndexGiveTheSameWorldOnAnyThread) {
  const WorldRandomiser r(shipped(), WorldParams{});
  std::vector<EpisodeWorld> here, there(50);
  for (int k = 0; k < 50; ++k) here.push_back(r.draw(7, k));
  // Drawn in reverse order on another thread: no hidden state between draws.
  std::thread t([&] {
    for (int k = 49; k >= 0; --k) there[k] = r.draw(7, k);
  });
  t.join();
  for (int k = 0; k < 50; ++k) EXPECT_TRUE(sameWorld(here[k], there[k])) << k;
  // Different indices and seeds give different worlds (and different noise streams).
  EXPECT_FALSE(sameWorld(r.draw(7, 0), r.draw(7, 1)));
  EXPECT_FALSE(sameWorld(r.draw(7, 0), r.draw(8, 0)));
  EXPECT_NE(r.draw(7, 0).noise_seed, r.draw(7, 1).noise_seed);
  // (seed, index) is not symmetric.
  EXPECT_FALSE(sameWorld(r.draw(3, 5), r.draw(5, 3)));
}

TEST(WorldRandomiser, DrawsStayInTheirRangesAndCoverThem) {
  const RandomisationConfig c = shipped();
  const WorldParams nominal = worldParamsOf(*FishSim(defaultModelPath()).model());
  const WorldRandomiser r(c, nominal);
  double kp_min = 1e9, kp_max = -1e9, speed_max = 0.0;
  int delays[3] = {0, 0, 0};
  bool current_quadrant[4] = {false, false, false, false};
  for (int k = 0; k < 2000; ++k) {
    const EpisodeWorld w = r.draw(11, k);
    EXPECT_NO_THROW(w.validate());
    const double body = w.params.body_fluid[0] / nominal.body_fluid[0];
    const double fin = w.params.fin_fluid[3] / nominal.fin_fluid[3];
    EXPECT_GE(body, 0.8 - 1e-12);
    EXPECT_LE(body, 1.2 + 1e-12);
    EXPECT_GE(fin, 0.8 - 1e-12);
    EXPECT_LE(fin, 1.2 + 1e-12);
    // One scale per class: all five coefficients move together.
    for (int i = 0; i < kNumFluidCoefficients; ++i) {
      EXPECT_NEAR(w.params.body_fluid[i], nominal.body_fluid[i] * body, 1e-12);
      EXPECT_NEAR(w.params.fin_fluid[i], nominal.fin_fluid[i] * fin, 1e-12);
    }
    const double kp = w.params.kp / nominal.kp;
    kp_min = std::min(kp_min, kp);
    kp_max = std::max(kp_max, kp);
    EXPECT_GE(w.params.mass_scale, 0.9);
    EXPECT_LE(w.params.mass_scale, 1.1);
    EXPECT_GE(w.params.inertia_scale, 0.9);
    EXPECT_LE(w.params.inertia_scale, 1.1);
    const double speed = std::hypot(w.params.wind[0], w.params.wind[1]);
    EXPECT_LE(speed, 0.03 + 1e-12);
    EXPECT_EQ(w.params.wind[2], 0.0);
    speed_max = std::max(speed_max, speed);
    if (speed > 0.005) current_quadrant[(w.params.wind[0] > 0 ? 0 : 1) + (w.params.wind[1] > 0 ? 0 : 2)] = true;
    EXPECT_LE(std::fabs(w.start_offset.x), 0.05);
    EXPECT_LE(std::fabs(w.start_offset.y), 0.05);
    EXPECT_LE(std::fabs(w.start_offset.yaw), 10.0 * M_PI / 180.0 + 1e-12);
    ASSERT_GE(w.params.command_delay_ticks, 0);
    ASSERT_LE(w.params.command_delay_ticks, 2);
    ++delays[w.params.command_delay_ticks];
    EXPECT_EQ(w.noise.heading, c.observation_noise.heading);
  }
  EXPECT_LT(kp_min, 0.76);
  EXPECT_GT(kp_max, 1.24);
  EXPECT_GT(speed_max, 0.029);
  for (int d = 0; d < 3; ++d) EXPECT_GT(delays[d], 500) << "delay " << d;
  for (bool q : current_quadrant) EXPECT_TRUE(q) << "the current comes from every direction";
}

TEST(WorldRandomiser, NarrowingOneRangeLeavesTheOtherDrawsAlone) {
  RandomisationConfig c = shipped();
  const WorldRandomiser wide(c, WorldParams{});
  c.kp_scale = Range{1.0, 1.0};
  const WorldRandomiser narrow(c, WorldParams{});
  for (int k = 0; k < 20; ++k) {
    const EpisodeWorld a = wide.draw(2, k), b = narrow.draw(2, k);
    EXPECT_EQ(b.params.kp, 4.0);
    EXPECT_EQ(a.params.mass_scale, b.params.mass_scale);
    EXPECT_EQ(a.params.wind, b.params.wind);
    EXPECT_EQ(a.params.command_delay_ticks, b.params.command_delay_ticks);
  }
}

TEST(WorldRandomiser, OffSwitchGivesTheNominalWorld) {
  RandomisationConfig c = shipped();
  c.enabled = false;
  WorldParams nominal;
  nominal.kp = 3.5;
  nominal.command_delay_ticks = 0;
  const WorldRandomiser r(c, nominal);
  for (int k = 0; k < 10; ++k) {
    const EpisodeWorld w = r.draw(1, k);
    EXPECT_EQ(describe(w), describe(nominalWorld(nominal)));
    EXPECT_TRUE(w.noise.isZero());
    EXPECT_EQ(w.params.command_delay_ticks, 0);
  }
  EXPECT_FALSE(randomisationConfigFromYaml(YAML::Load("enabled: false"), "x").enabled);
}

TEST(WorldRandomiser, MissingKeysStayNominal) {
  const RandomisationConfig c = randomisationConfigFromYaml(YAML::Load("kp_scale: [0.5, 0.5]"), "x");
  const WorldRandomiser r(c, WorldParams{});
  const EpisodeWorld w = r.draw(1, 0);
  EXPECT_DOUBLE_EQ(w.params.kp, 2.0);
  EXPECT_EQ(w.params.mass_scale, 1.0);
  EXPECT_EQ(w.params.wind[0], 0.0);
  EXPECT_EQ(w.params.command_delay_ticks, 0);
  EXPECT_TRUE(w.noise.isZero());
}

TEST(WorldRandomiser, RefusedRangesNameTheirKey) {
  struct Case {
    const char* yaml;
    const char* key;
  };
  const Case cases[] = {
      {"kp_scale: [1.2, 0.8]", "kp_scale has lo 1.2 > hi 0.8"},
      {"kp_scale: [0.0, 1.0]", "kp_scale must be > 0"},
      {"mass_scale: [-0.1, 1.0]", "mass_scale must be > 0"},
      {"inertia_scale: [0, 1]", "inertia_scale must be > 0"},
      {"fluid_scale: {fin: [-0.1, 1.0]}", "fluid_scale.fin must be >= 0"},
      {"fluid_scale: {body: [1.1, 0.9]}", "fluid_scale.body has lo"},
      {"fluid_scale: {tail: [1, 1]}", "fluid_scale.tail is not a known key"},
      {"current: {speed: [-0.01, 0.03]}", "current.speed must be >= 0"},
      {"current: {direction_deg: [90, 0]}", "current.direction_deg has lo"},
      {"start: {yaw_deg: [10, -10]}", "start.yaw_deg has lo"},
      {"start: {z: [0, 1]}", "start.z is not a known key"},
      {"observation_noise: {heading: -0.1}", "observation_noise.heading must be a standard deviation >= 0"},
      {"observation_noise: {compass: 0.1}", "observation_noise.compass is not a known key"},
      {"delay_ticks: [2, 1]", "delay_ticks has lo"},
      {"delay_ticks: [0, 1.5]", "delay_ticks must be whole ticks"},
      {"delay_ticks: [-1, 1]", "delay_ticks must be within"},
      {"servo_zero: [0.05, -0.05]", "servo_zero has lo"},
      {"servo_zero: [-0.4, 0.05]", "servo_zero must be within +-0.3 rad"},
      {"kp_scal: [1, 1]", "kp_scal is not a known key"},
      {"kp_scale: 1.0", "kp_scale must be a range [lo, hi]"},
      {"kp_scale: [a, 1]", "kp_scale[0] must be a number"},
      {"enabled: perhaps", "enabled must be true or false"},
      {"phases: cpg", "phases must be all, es or compensator, got 'cpg'"},
      {"phases: [es]", "phases must be all, es or compensator"},
  };
  for (const Case& c : cases) {
    const std::string m = refusal(c.yaml);
    EXPECT_NE(m.find(c.key), std::string::npos) << c.yaml << " -> '" << m << "'";
    EXPECT_NE(m.find("test.yaml"), std::string::npos) << m;
  }
  EXPECT_EQ(refusal("kp_scale: [0.75, 1.25]"), "");
  // The constructor validates a config built in code too.
  RandomisationConfig bad;
  bad.mass_scale = Range{0.0, 1.0};
  EXPECT_THROW(WorldRandomiser(bad, WorldParams{}), std::invalid_argument);
}

TEST(WorldRandomiser, PhasesDefaultToAllAndAreRead) {
  EXPECT_EQ(shipped().phases, RandomisedPhases::kAll);
  EXPECT_EQ(randomisationConfigFromYaml(YAML::Load("kp_scale: [1, 1]"), "x").phases, RandomisedPhases::kAll);
  EXPECT_EQ(randomisationConfigFromYaml(YAML::Load("phases: es"), "x").phases, RandomisedPhases::kEs);
  EXPECT_EQ(randomisationConfigFromYaml(YAML::Load("phases: compensator"), "x").phases,
            RandomisedPhases::kCompensator);
  EXPECT_EQ(randomisationConfigFromYaml(YAML::Load("phases: all"), "x").phases, RandomisedPhases::kAll);
  EXPECT_STREQ(toString(RandomisedPhases::kCompensator), "compensator");
}

TEST(WorldRandomiser, MissingFileIsNamed) {
  try {
    loadRandomisationConfig("/nonexistent/randomisation.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/randomisation.yaml"), std::string::npos);
  }
}

TEST(ObservationNoise, StreamIsFixedAndZeroNoiseChangesNothingButTheDraws) {
  FishState s;
  s.pose = Pose2D{1.0, 2.0, 0.3};
  s.v_forward = 0.2;
  s.q << 0.1, 0.2, 0.3, 0.4;
  ObservationNoise n;
  Rng a(5), b(5);
  const FishState same = noisyObservation(s, n, &a);
  EXPECT_EQ(same.pose.yaw, s.pose.yaw);
  EXPECT_EQ(same.q, s.q);
  n.heading = 0.1;
  n.joint_angle = 0.01;
  const FishState noisy = noisyObservation(s, n, &b);
  EXPECT_NE(noisy.pose.yaw, s.pose.yaw);
  EXPECT_NE(noisy.q, s.q);
  EXPECT_EQ(noisy.pose.x, s.pose.x);  // position std 0
  // Both streams drew the same number of normals.
  EXPECT_EQ(a.state(), b.state());
  n.speed = -1.0;
  try {
    n.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("observation_noise.speed"), std::string::npos);
  }
}

}  // namespace
TEST(WorldRandomiser, ServoZerosAreDrawnApartAfterEverythingElse) {
  RandomisationConfig c = shipped();
  const WorldRandomiser without(c, WorldParams{});
  c.servo_zero = Range{-0.03, 0.03};
  WorldParams nominal;
  nominal.servo_zero[0] = 0.05;  // a tank model's own zero is the centre
  const WorldRandomiser with(c, nominal);
  bool servos_differ = false;
  for (int k = 0; k < 50; ++k) {
    const EpisodeWorld a = without.draw(3, k), b = with.draw(3, k);
    EXPECT_EQ(a.params.kp, b.params.kp);
    EXPECT_EQ(a.params.wind, b.params.wind);
    EXPECT_EQ(a.start_offset.yaw, b.start_offset.yaw);
    EXPECT_EQ(a.params.command_delay_ticks, b.params.command_delay_ticks);
    EXPECT_EQ(a.params.servo_zero, WorldParams{}.servo_zero);
    EXPECT_NEAR(b.params.servo_zero[0], 0.05, 0.03 + 1e-12);
    for (int i = 1; i < kNumJoints; ++i) EXPECT_LE(std::abs(b.params.servo_zero[i]), 0.03) << i;
    servos_differ = servos_differ || b.params.servo_zero[1] != b.params.servo_zero[2];
    b.params.validate();
  }
  EXPECT_TRUE(servos_differ);
  EXPECT_DOUBLE_EQ(randomisationConfigFromYaml(YAML::Load("servo_zero: [-0.02, 0.01]"), "x").servo_zero.lo, -0.02);
}

}  // namespace asc_fish
