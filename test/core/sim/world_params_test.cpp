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
