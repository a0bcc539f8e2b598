// WorldParams: validation naming the key, reading and applying to the fish model, writing an MJCF.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <cmath>
#include <string>
#include <vector>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/sim/world_params.h"

using namespace asc_fish;

namespace {

std::string messageOf(const WorldParams& p) {
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(WorldParams, RefusedValuesNameTheirKey) {
  WorldParams p;
  p.kp = 0.0;
  EXPECT_NE(messageOf(p).find("kp"), std::string::npos) << messageOf(p);
  p = WorldParams{};
  p.fin_fluid[3] = -1.0;
  EXPECT_NE(messageOf(p).find("fin.kutta_lift"), std::string::npos) << messageOf(p);
  p = WorldParams{};
  p.mass_scale = -0.5;
  EXPECT_NE(messageOf(p).find("mass_scale"), std::string::npos);
  p = WorldParams{};
  p.inertia_scale = std::nan("");
  EXPECT_NE(messageOf(p).find("inertia_scale"), std::string::npos);
  p = WorldParams{};
  p.wind[1] = INFINITY;
  EXPECT_NE(messageOf(p).find("wind_y"), std::string::npos);
  p = WorldParams{};
  p.command_delay_ticks = -1;
  EXPECT_NE(messageOf(p).find("command_delay_ticks"), std::string::npos);
  EXPECT_EQ(messageOf(WorldParams{}), "");
}

TEST(WorldParams, KeysRoundTripAndUnknownKeyIsNamed) {
  WorldParams p;
  for (const std::string& key : worldParamKeys()) {
    setWorldParam(&p, key, 0.123);
    EXPECT_DOUBLE_EQ(worldParam(p, key), 0.123) << key;
  }
  try {
    setWorldParam(&p, "fin.kutta", 1.0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'fin.kutta'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fin.kutta_lift"), std::string::npos) << e.what();
  }
}

TEST(WorldParams, WithKeysSetsThemAndRefusesBadRequestsNamingTheKey) {
  const WorldParams base;
  const WorldParams p = worldParamsWith(base, {"kp", "wind_y", "fin.kutta_lift"}, {3.5, -0.02, 1.4}, 2);
  EXPECT_EQ(p.kp, 3.5);
  EXPECT_EQ(p.wind[1], -0.02);
  EXPECT_EQ(p.fin_fluid[3], 1.4);
  EXPECT_EQ(p.command_delay_ticks, 2);
  EXPECT_EQ(p.body_fluid, base.body_fluid) << "a key not given keeps the base's value";
  const auto message = [&](const std::vector<std::string>& k, const std::vector<double>& v, int delay) {
    try {
      worldParamsWith(base, k, v, delay);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({"kp"}, {-1.0}, 0).find("kp"), std::string::npos);
  EXPECT_NE(message({"mass_scale"}, {std::nan("")}, 0).find("mass_scale"), std::string::npos);
  EXPECT_NE(message({"kp", "kp"}, {3.0, 4.0}, 0).find("kp is given twice"), std::string::npos);
  EXPECT_NE(message({"kp", "wind_x"}, {3.0}, 0).find("2 keys but 1 values"), std::string::npos);
  EXPECT_NE(message({"wind"}, {0.0}, 0).find("'wind'"), std::string::npos);
  EXPECT_NE(message({}, {}, -1).find("command_delay_ticks"), std::string::npos);
  EXPECT_EQ(message({}, {}, 0), "");
}

TEST(WorldParams, RestoreGivesBackTheBaseValuesExactly) {
  FishSim base(defaultModelPath());
  FishSim sim(base);
  WorldParams p = worldParamsOf(*base.model());
  p.kp = 3.1;
  p.mass_scale = 1.07;
  p.wind = {0.0, 0.03, 0.0};
  p.body_fluid[0] = 0.41;
  applyWorldParams(p, *base.model(), sim.mutableModel());
  restoreWorldParams(*base.model(), sim.mutableModel());
  const mjModel& a = *base.model();
  const mjModel& b = *sim.model();
  for (int i = 0; i < mjNFLUID * a.ngeom; ++i) EXPECT_EQ(a.geom_fluid[i], b.geom_fluid[i]) << i;
  for (int i = 0; i < a.nbody; ++i) EXPECT_EQ(a.body_mass[i], b.body_mass[i]) << i;
  for (int i = 0; i < mjNBIAS * a.nu; ++i) EXPECT_EQ(a.actuator_biasprm[i], b.actuator_biasprm[i]) << i;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a.opt.wind[i], b.opt.wind[i]);
}

TEST(WorldParams, ReadsTheShippedModel) {
  FishSim sim(defaultModelPath());
  const WorldParams p = worldParamsOf(*sim.model());
  const FluidCoefficients body{0.3, 0.0, 0.5, 3.0, 0.0}, fin{1.0, 0.25, 0.5, 1.0, 0.0};
  EXPECT_EQ(p.body_fluid, body);
  EXPECT_EQ(p.fin_fluid, fin);
  EXPECT_DOUBLE_EQ(p.kp, 4.0);
  EXPECT_DOUBLE_EQ(p.wind[0], 0.0);
}

TEST(WorldParams, ApplyIsAbsoluteAndScalesDoNotCompound) {
  FishSim base(defaultModelPath());
  FishSim sim(base);
  WorldParams p = worldParamsOf(*base.model());
  p.fin_fluid[0] = 1.7;
  p.body_fluid[3] = 2.2;
  p.kp = 3.0;
  p.mass_scale = 1.1;
  p.inertia_scale = 0.9;
  p.wind = {0.01, -0.02, 0.0};
  applyWorldParams(p, *base.model(), sim.mutableModel());
  applyWorldParams(p, *base.model(), sim.mutableModel());
  const WorldParams back = worldParamsOf(*sim.model());
  EXPECT_EQ(back.fin_fluid, p.fin_fluid);
  EXPECT_EQ(back.body_fluid, p.body_fluid);
  EXPECT_DOUBLE_EQ(back.kp, 3.0);
  EXPECT_DOUBLE_EQ(back.wind[1], -0.02);
  const int head = mj_name2id(sim.model(), mjOBJ_BODY, "head");
  EXPECT_NEAR(sim.model()->body_mass[head], 1.528 * 1.1, 1e-12);
  EXPECT_NEAR(sim.model()->body_inertia[3 * head + 2], 0.029 * 0.9, 1e-12);
  // The servo follows the new gain: its bias is -K_p times the angle.
  EXPECT_DOUBLE_EQ(sim.model()->actuator_biasprm[mjNBIAS * 2 + 1], -3.0);

  WorldParams bad = p;
  bad.kp = -1.0;
  EXPECT_THROW(applyWorldParams(bad, *base.model(), sim.mutableModel()), std::invalid_argument);
}

TEST(WorldParams, WritesAModelThatLoadsWithTheSameParameters) {
  FishSim base(defaultModelPath());
  WorldParams p = worldParamsOf(*base.model());
  p.fin_fluid = {1.2345, 0.2, 0.6, 1.3, 0.0};
  p.body_fluid = {0.35, 0.0, 0.45, 2.5, 0.0};
  p.kp = 3.5;
  p.mass_scale = 1.05;
  const std::string out = (std::filesystem::temp_directory_path() / "asc_fish_world_params_test.xml").string();
  writeModelXml(defaultModelPath(), p, out, "test -- model");
  FishSim loaded(out);
  const WorldParams back = worldParamsOf(*loaded.model());
  for (int i = 0; i < kNumFluidCoefficients; ++i) {
    EXPECT_NEAR(back.fin_fluid[i], p.fin_fluid[i], 1e-6) << i;
    EXPECT_NEAR(back.body_fluid[i], p.body_fluid[i], 1e-6) << i;
  }
  EXPECT_NEAR(back.kp, 3.5, 1e-9);
  const int head = mj_name2id(loaded.model(), mjOBJ_BODY, "head");
  EXPECT_NEAR(loaded.model()->body_mass[head], 1.528 * 1.05, 1e-5);
  std::remove(out.c_str());

  try {
    writeModelXml("/nonexistent/fish.xml", p, out);
    FAIL() << "no exception";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/fish.xml"), std::string::npos) << e.what();
  }
}

TEST(WorldParams, ServoZeroAndGainHaveKeysAndBoundsNamingThem) {
  WorldParams p;
  EXPECT_EQ(worldParam(p, "zero_joint1"), 0.0);
  EXPECT_EQ(worldParam(p, "gain_joint4"), 1.0);
  setWorldParam(&p, "zero_joint3", -0.05);
  setWorldParam(&p, "gain_joint2", 1.2);
  EXPECT_EQ(p.servo_zero[2], -0.05);
  EXPECT_EQ(p.servo_gain[1], 1.2);
  EXPECT_EQ(messageOf(p), "");
  p.servo_zero[0] = 0.31;
  EXPECT_NE(messageOf(p).find("zero_joint1 must be within +-0.3 rad, got 0.31"), std::string::npos) << messageOf(p);
  p.servo_zero[0] = std::nan("");
  EXPECT_NE(messageOf(p).find("zero_joint1"), std::string::npos) << messageOf(p);
  p = WorldParams{};
  p.servo_gain[3] = 0.4;
  EXPECT_NE(messageOf(p).find("gain_joint4 must be within [0.5, 1.5], got 0.4"), std::string::npos) << messageOf(p);
  p.servo_gain[3] = INFINITY;
  EXPECT_NE(messageOf(p).find("gain_joint4"), std::string::npos) << messageOf(p);
  // What a set_world request gives them.
  const WorldParams w = worldParamsWith(WorldParams{}, {"zero_joint1", "gain_joint1"}, {0.05, 0.9}, 0);
  EXPECT_EQ(w.servo_zero[0], 0.05);
  EXPECT_EQ(w.servo_gain[0], 0.9);
  EXPECT_THROW(worldParamsWith(WorldParams{}, {"zero_joint2"}, {-0.5}, 0), std::invalid_argument);
}

TEST(WorldParams, ServoZeroAndGainAreWrittenReadBackAndRestored) {
  FishSim base(defaultModelPath());
  FishSim sim(base);
  WorldParams p = worldParamsOf(*base.model());
  EXPECT_EQ(p.servo_zero, (std::array<double, 4>{0.0, 0.0, 0.0, 0.0}));
  EXPECT_EQ(p.servo_gain, (std::array<double, 4>{1.0, 1.0, 1.0, 1.0}));
  p.kp = 3.0;
  p.servo_zero = {0.05, 0.0, -0.02, 0.01};
  p.servo_gain = {1.0, 1.1, 0.9, 1.0};
  applyWorldParams(p, *base.model(), sim.mutableModel());
  const mjModel& m = *sim.model();
  const int a1 = mj_name2id(&m, mjOBJ_ACTUATOR, "servo1"), a2 = mj_name2id(&m, mjOBJ_ACTUATOR, "servo2");
  // force = kp * gain * ctrl + kp * zero - kp * q: K_p multiplies both.
  EXPECT_DOUBLE_EQ(m.actuator_gainprm[mjNGAIN * a1], 3.0);
  EXPECT_DOUBLE_EQ(m.actuator_biasprm[mjNBIAS * a1], 0.15);
  EXPECT_DOUBLE_EQ(m.actuator_biasprm[mjNBIAS * a1 + 1], -3.0);
  EXPECT_DOUBLE_EQ(m.actuator_gainprm[mjNGAIN * a2], 3.3);
  const WorldParams back = worldParamsOf(m);
  EXPECT_DOUBLE_EQ(back.kp, 3.0);
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_NEAR(back.servo_zero[i], p.servo_zero[i], 1e-15) << i;
    EXPECT_NEAR(back.servo_gain[i], p.servo_gain[i], 1e-15) << i;
  }
  restoreWorldParams(*base.model(), sim.mutableModel());
  for (int i = 0; i < mjNBIAS * m.nu; ++i) EXPECT_EQ(m.actuator_biasprm[i], base.model()->actuator_biasprm[i]) << i;
  for (int i = 0; i < mjNGAIN * m.nu; ++i) EXPECT_EQ(m.actuator_gainprm[i], base.model()->actuator_gainprm[i]) << i;
}

TEST(WorldParams, AServoHoldsGainTimesCommandPlusZero) {
  FishSim base(defaultModelPath());
  FishSim sim(base);
  WorldParams p = worldParamsOf(*base.model());
  p.servo_zero = {0.05, 0.0, -0.03, 0.0};
  p.servo_gain = {1.0, 1.2, 1.0, 0.8};
  applyWorldParams(p, *base.model(), sim.mutableModel());
  JointVector command;
  command << 0.1, 0.2, 0.0, -0.25;
  for (int k = 0; k < 150; ++k) ASSERT_TRUE(sim.step(command).ok);  // 3 s: the servos have settled
  const JointVector q = sim.observe().q;
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_NEAR(q[i], p.servo_gain[i] * command[i] + p.servo_zero[i], 0.003) << jointNames()[i];
  }
}

TEST(WorldParams, ServoZeroAndGainSurviveWritingTheModel) {
  WorldParams p;
  {
    FishSim base(defaultModelPath());
    p = worldParamsOf(*base.model());
  }
  p.servo_zero = {0.05, 0.0, 0.0, -0.01};
  p.servo_gain = {1.0, 1.0, 1.25, 1.0};
  p.kp = 3.5;
  const std::string out = (std::filesystem::temp_directory_path() / "asc_fish_world_params_servo_test.xml").string();
  writeModelXml(defaultModelPath(), p, out);
  FishSim loaded(out);
  const WorldParams back = worldParamsOf(*loaded.model());
  EXPECT_NEAR(back.kp, 3.5, 1e-9);
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_NEAR(back.servo_zero[i], p.servo_zero[i], 1e-9) << i;
    EXPECT_NEAR(back.servo_gain[i], p.servo_gain[i], 1e-9) << i;
  }
  std::remove(out.c_str());
}
