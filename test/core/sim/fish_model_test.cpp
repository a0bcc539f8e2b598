// The shipped model must be the fish of the paper's Table I, with the joints and servos of IV-A.
#include <gtest/gtest.h>

#include <cmath>

#include "asc_fish/core/sim/fish_sim.h"

using namespace asc_fish;

namespace {

struct LinkSpec {
  const char* body;
  double mass, length, com, izz;
};
// Paper, Table I (I_z in kg m^2).
constexpr LinkSpec kTable1[] = {{"head", 1.528, 0.291, 0.18, 290e-4},
                                {"link1", 0.159, 0.062, 0.044, 1.8e-4},
                                {"link2", 0.159, 0.062, 0.044, 1.8e-4},
                                {"link3", 0.171, 0.062, 0.045, 2.0e-4},
                                {"link4", 0.091, 0.137, 0.037, 1.6e-4}};

void expectWithin1Percent(double actual, double expected, const std::string& what) {
  EXPECT_NEAR(actual, expected, 0.01 * std::abs(expected)) << what;
}

}  // namespace

TEST(FishModel, MatchesTableOne) {
  FishSim sim(defaultModelPath());
  const mjModel* m = sim.model();
  double total_mass = 0.0;
  for (int i = 0; i < 5; ++i) {
    const LinkSpec& spec = kTable1[i];
    const int b = mj_name2id(m, mjOBJ_BODY, spec.body);
    ASSERT_GE(b, 0) << spec.body;
    expectWithin1Percent(m->body_mass[b], spec.mass, std::string(spec.body) + " mass");
    expectWithin1Percent(m->body_inertia[3 * b + 2], spec.izz, std::string(spec.body) + " I_z");
    // CoM on the local x axis, behind the link's front end.
    expectWithin1Percent(-m->body_ipos[3 * b], spec.com, std::string(spec.body) + " CoM");
    EXPECT_NEAR(m->body_ipos[3 * b + 1], 0.0, 1e-12);
    total_mass += m->body_mass[b];
    // Length: the next link hangs at -l_i; the tail's geoms end at -l_4.
    if (i < 4) {
      const int next = mj_name2id(m, mjOBJ_BODY, kTable1[i + 1].body);
      ASSERT_EQ(m->body_parentid[next], b);
      expectWithin1Percent(-m->body_pos[3 * next], spec.length, std::string(spec.body) + " length");
    } else {
      double tail_end = 0.0;
      for (int g = 0; g < m->ngeom; ++g) {
        if (m->geom_bodyid[g] != b) continue;
        tail_end = std::min(tail_end, m->geom_pos[3 * g] - m->geom_size[3 * g]);
      }
      expectWithin1Percent(-tail_end, spec.length, "tail length");
    }
  }
  expectWithin1Percent(total_mass, 2.108, "total mass (Table I)");
  // Overall length 0.614 m, nose to fin tip.
  double length = 0.0;
  for (int i = 0; i < 5; ++i) length += kTable1[i].length;
  expectWithin1Percent(length, 0.614, "overall length");
}

TEST(FishModel, JointsAndServos) {
  FishSim sim(defaultModelPath());
  const mjModel* m = sim.model();
  EXPECT_EQ(m->nq, 7);
  EXPECT_EQ(m->nu, 4);
  EXPECT_EQ(m->opt.integrator, mjINT_IMPLICIT);
  EXPECT_NEAR(m->opt.density, 1000.0, 1.0);
  for (int i = 0; i < kNumJoints; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, jointNames()[i].c_str());
    ASSERT_GE(j, 0);
    EXPECT_EQ(m->jnt_type[j], mjJNT_HINGE);
    EXPECT_TRUE(m->jnt_limited[j]);
    EXPECT_NEAR(m->jnt_range[2 * j], -kJointLimit, 1e-6);
    EXPECT_NEAR(m->jnt_range[2 * j + 1], kJointLimit, 1e-6);
    EXPECT_DOUBLE_EQ(m->jnt_axis[3 * j + 2], 1.0);  // yaw
    // Position servo with K_p = 4: gain 4 on ctrl, -4 on the joint angle.
    const int a = i;
    EXPECT_EQ(m->actuator_trnid[2 * a], j);
    EXPECT_DOUBLE_EQ(m->actuator_gainprm[mjNGAIN * a], 4.0);
    EXPECT_DOUBLE_EQ(m->actuator_biasprm[mjNBIAS * a + 1], -4.0);
  }
  // Every geom that swims uses MuJoCo's ellipsoid fluid model.
  int fluid_geoms = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0) continue;
    EXPECT_GT(m->geom_fluid[mjNFLUID * g], 0.0) << "geom " << g << " has no ellipsoid fluid model";
    ++fluid_geoms;
  }
  EXPECT_GE(fluid_geoms, 5);
}
