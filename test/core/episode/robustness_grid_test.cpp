// The robustness grid: the documented worlds, each valid, one quantity perturbed at a time.
#include "asc_fish/core/episode/robustness_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

namespace asc_fish {
namespace {

TEST(RobustnessGrid, HasTheDocumentedWorlds) {
  ObservationNoise noise;
  noise.heading = 0.02;
  const WorldParams nominal;
  const std::vector<NamedWorld> grid = robustnessGrid(nominal, noise);
  std::map<std::string, int> per_family;
  std::set<std::string> names;
  for (const NamedWorld& w : grid) {
    ++per_family[w.family];
    EXPECT_TRUE(names.insert(w.name).second) << "duplicate " << w.name;
    EXPECT_NO_THROW(w.world.validate()) << w.name;
  }
  EXPECT_EQ(per_family, (std::map<std::string, int>{{"nominal", 1}, {"fluid", 6}, {"kp", 2}, {"mass", 2},
                                                     {"current", 16}, {"heading", 4}, {"delay", 2}, {"noise", 3}}));
  EXPECT_EQ(grid.front().name, "nominal");
  EXPECT_EQ(describe(grid.front().world), describe(nominalWorld(nominal)));
}

TEST(RobustnessGrid, PerturbsAtTheEdgesOfTheGoalRanges) {
  const WorldParams nominal;
  double kp_lo = 1e9, kp_hi = 0, max_current = 0, max_yaw = 0;
  bool head_on_task1 = false;
  for (const NamedWorld& w : robustnessGrid(nominal, ObservationNoise{})) {
    const WorldParams& p = w.world.params;
    kp_lo = std::min(kp_lo, p.kp / nominal.kp);
    kp_hi = std::max(kp_hi, p.kp / nominal.kp);
    const double c = std::hypot(p.wind[0], p.wind[1]);
    max_current = std::max(max_current, c);
    if (c > 0.029 && p.wind[0] < -0.029) head_on_task1 = true;  // water flowing to -x
    max_yaw = std::max(max_yaw, std::fabs(w.world.start_offset.yaw));
    // Only its own family's quantity differs from nominal.
    if (w.family != "current") {
      EXPECT_EQ(c, 0.0) << w.name;
    }
    if (w.family != "kp") {
      EXPECT_EQ(p.kp, nominal.kp) << w.name;
    }
    if (w.family != "mass") {
      EXPECT_EQ(p.mass_scale, 1.0) << w.name;
    }
    if (w.family != "delay") {
      EXPECT_EQ(p.command_delay_ticks, 0) << w.name;
    }
    if (w.family != "fluid") {
      EXPECT_EQ(p.fin_fluid, nominal.fin_fluid) << w.name;
    }
  }
  EXPECT_DOUBLE_EQ(kp_lo, 0.75);
  EXPECT_DOUBLE_EQ(kp_hi, 1.25);
  EXPECT_NEAR(max_current, 0.03, 1e-12);
  EXPECT_TRUE(head_on_task1);
  EXPECT_NEAR(max_yaw, 10.0 * M_PI / 180.0, 1e-12);
}

}  // namespace
}  // namespace asc_fish
