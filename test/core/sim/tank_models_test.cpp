// The rehearsal tank's models (models/tank/, launch/tank.launch tank_model:=) are models/fish.xml with
// exactly the change each one's comment names, so the tank's fish differs from the trained one in a
// known way and in nothing else.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "asc_fish/core/cpg/travelling_wave.h"
#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/sim/world_params.h"

using namespace asc_fish;

namespace {

const std::string kTank = std::string(ASC_FISH_SOURCE_DIR) + "/models/tank/";

// Every model field the two share that WorldParams does not describe: the body, joints, servos' range.
void expectSameFishApartFromWorldParams(const mjModel& a, const mjModel& b) {
  ASSERT_EQ(a.nbody, b.nbody);
  ASSERT_EQ(a.ngeom, b.ngeom);
  ASSERT_EQ(a.njnt, b.njnt);
  ASSERT_EQ(a.nu, b.nu);
  for (int i = 0; i < 3 * a.nbody; ++i) EXPECT_EQ(a.body_pos[i], b.body_pos[i]);
  for (int i = 0; i < a.nbody; ++i) EXPECT_EQ(a.body_mass[i], b.body_mass[i]);
  for (int i = 0; i < 3 * a.nbody; ++i) EXPECT_EQ(a.body_inertia[i], b.body_inertia[i]);
  for (int i = 0; i < 3 * a.ngeom; ++i) EXPECT_EQ(a.geom_size[i], b.geom_size[i]);
  for (int i = 0; i < 2 * a.njnt; ++i) EXPECT_EQ(a.jnt_range[i], b.jnt_range[i]);
  for (int i = 0; i < 2 * a.nu; ++i) EXPECT_EQ(a.actuator_ctrlrange[i], b.actuator_ctrlrange[i]);
  EXPECT_EQ(a.opt.timestep, b.opt.timestep);
  EXPECT_EQ(a.opt.density, b.opt.density);
  EXPECT_EQ(a.opt.viscosity, b.opt.viscosity);
}

}  // namespace

TEST(TankModels, FluidPlus25HasEveryFluidCoefficient25PercentLarger) {
  const FishSim nominal(defaultModelPath()), tank(kTank + "fluid_plus25.xml");
  const WorldParams n = worldParamsOf(*nominal.model()), t = worldParamsOf(*tank.model());
  for (int i = 0; i < kNumFluidCoefficients; ++i) {
    EXPECT_DOUBLE_EQ(t.body_fluid[i], 1.25 * n.body_fluid[i]) << "body." << fluidCoefficientNames()[i];
    EXPECT_DOUBLE_EQ(t.fin_fluid[i], 1.25 * n.fin_fluid[i]) << "fin." << fluidCoefficientNames()[i];
  }
  EXPECT_EQ(t.kp, n.kp);
  EXPECT_EQ(t.wind, n.wind);
  expectSameFishApartFromWorldParams(*nominal.model(), *tank.model());
}

TEST(TankModels, KpMinus20HasServos20PercentWeaker) {
  const FishSim nominal(defaultModelPath()), tank(kTank + "kp_minus20.xml");
  const WorldParams n = worldParamsOf(*nominal.model()), t = worldParamsOf(*tank.model());
  EXPECT_DOUBLE_EQ(t.kp, 0.8 * n.kp);
  EXPECT_EQ(t.body_fluid, n.body_fluid);
  EXPECT_EQ(t.fin_fluid, n.fin_fluid);
  expectSameFishApartFromWorldParams(*nominal.model(), *tank.model());
}

TEST(TankModels, Joint1ZeroPlus005HasJoint1sServoZero005RadOff) {
  const FishSim nominal(defaultModelPath()), tank(kTank + "joint1_zero_plus005.xml");
  const WorldParams n = worldParamsOf(*nominal.model()), t = worldParamsOf(*tank.model());
  EXPECT_DOUBLE_EQ(t.servo_zero[0], 0.05);
  for (int i = 1; i < kNumJoints; ++i) EXPECT_EQ(t.servo_zero[i], 0.0) << jointNames()[i];
  EXPECT_EQ(t.servo_gain, n.servo_gain);
  EXPECT_EQ(t.kp, n.kp);
  EXPECT_EQ(t.body_fluid, n.body_fluid);
  EXPECT_EQ(t.fin_fluid, n.fin_fluid);
  EXPECT_EQ(t.wind, n.wind);
  expectSameFishApartFromWorldParams(*nominal.model(), *tank.model());
  // The file's servos are exactly what applyWorldParams makes of the nominal model with that zero.
  FishSim made(nominal);
  WorldParams p = n;
  p.servo_zero[0] = 0.05;
  applyWorldParams(p, *nominal.model(), made.mutableModel());
  const mjModel& a = *made.model();
  const mjModel& b = *tank.model();
  for (int u = 0; u < a.nu; ++u) {
    EXPECT_EQ(a.actuator_gaintype[u], b.actuator_gaintype[u]) << u;
    EXPECT_EQ(a.actuator_biastype[u], b.actuator_biastype[u]) << u;
    EXPECT_EQ(a.actuator_trnid[2 * u], b.actuator_trnid[2 * u]) << u;
  }
  for (int i = 0; i < mjNGAIN * a.nu; ++i) EXPECT_EQ(a.actuator_gainprm[i], b.actuator_gainprm[i]) << i;
  for (int i = 0; i < mjNBIAS * a.nu; ++i) EXPECT_EQ(a.actuator_biasprm[i], b.actuator_biasprm[i]) << i;
}

// The model's zero and the tank simulator's ~servo_zero_offsets (FishSimOptions) are one fault: the
// hand gait turns the same way in both, and away from the nominal fish's course.
TEST(TankModels, Joint1ZeroPlus005TurnsTheHandGaitAsTheSimulatorsOffsetDoes) {
  FishSimOptions offset;
  offset.servo_zero_offsets << 0.05, 0.0, 0.0, 0.0;
  FishSim tank(kTank + "joint1_zero_plus005.xml"), simulator_offset(defaultModelPath(), offset),
      nominal(defaultModelPath());
  for (int k = 0; k < 500; ++k) {  // 10 s
    for (FishSim* s : {&tank, &simulator_offset, &nominal}) ASSERT_TRUE(s->step(handGait().at(s->time())).ok);
  }
  const Pose2D a = tank.observe().pose, b = simulator_offset.observe().pose, n = nominal.observe().pose;
  EXPECT_GT(std::abs(a.yaw - n.yaw), 0.1) << "a 0.05 rad zero turns the fish";
  EXPECT_NEAR(a.yaw, b.yaw, 1e-6);
  EXPECT_NEAR(a.x, b.x, 1e-6);
  EXPECT_NEAR(a.y, b.y, 1e-6);
}
