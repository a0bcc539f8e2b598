// The rehearsal tank's models (models/tank/, launch/tank.launch tank_model:=) are models/fish.xml with
// exactly the change each one's comment names, so the tank's fish differs from the trained one in a
// known way and in nothing else.
#include <gtest/gtest.h>

#include <string>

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
