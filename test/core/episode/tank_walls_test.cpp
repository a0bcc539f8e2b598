// TankWalls: parsing and refusals, clearance and the nearest wall, whether a task fits.
#include "asc_fish/core/episode/tank_walls.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

namespace asc_fish {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(TankWalls, ParsesSpacesAndCommasAndPrintsWhatItReads) {
  const TankWalls w = parseTankWalls("-0.5 4.5, -1 1");
  EXPECT_EQ(w.x_min, -0.5);
  EXPECT_EQ(w.x_max, 4.5);
  EXPECT_EQ(w.y_min, -1.0);
  EXPECT_EQ(w.y_max, 1.0);
  const TankWalls back = parseTankWalls(toText(w));
  EXPECT_EQ(back.x_max, w.x_max);
  EXPECT_EQ(back.y_min, w.y_min);
}

TEST(TankWalls, RefusesWhatIsNotARectangleNamingIt) {
  for (const char* bad : {"", "1 2 3", "1 2 3 4 5", "0 4m -1 1", "0 four -1 1", "4 0 -1 1", "0 4 1 1", "0 inf -1 1", "0 nan -1 1"}) {
    EXPECT_THAT([&] { parseTankWalls(bad, "~tank"); }, ThrowsMessage<std::invalid_argument>(HasSubstr("~tank"))) << bad;
  }
}

TEST(TankWalls, ClearanceIsPositiveInsideNegativeOutsideAndNamesTheNearestWall) {
  const TankWalls w = parseTankWalls("0 4 -1 1");
  EXPECT_DOUBLE_EQ(w.clearance({2.0, 0.0}), 1.0);
  EXPECT_NEAR(w.clearance({3.8, 0.0}), 0.2, 1e-12);
  EXPECT_NEAR(w.clearance({4.3, 0.0}), -0.3, 1e-12);
  EXPECT_TRUE(w.contains({3.8, 0.0}, 0.1));
  EXPECT_FALSE(w.contains({3.8, 0.0}, 0.3));
  EXPECT_STREQ(w.nearestWall({3.9, 0.0}), "x_max");
  EXPECT_STREQ(w.nearestWall({0.1, 0.5}), "x_min");
  EXPECT_STREQ(w.nearestWall({2.0, -0.95}), "y_min");
  EXPECT_STREQ(w.nearestWall({2.0, 0.95}), "y_max");
}

TEST(TankWalls, SaysWhichPointOfATaskDoesNotFit) {
  TaskSpec task;
  task.name = "task1";
  task.targets = {{4.0, 0.0}};
  EXPECT_EQ(parseTankWalls("-1 5 -1 1").whyTaskDoesNotFit(task, 0.5), "");
  const std::string why = parseTankWalls("-1 4.2 -1 1").whyTaskDoesNotFit(task, 0.5);
  EXPECT_THAT(why, HasSubstr("task1"));
  EXPECT_THAT(why, HasSubstr("target 1 (4, 0)"));
  EXPECT_THAT(why, HasSubstr("-1 4.2 -1 1"));
  EXPECT_THAT(parseTankWalls("0.2 5 -1 1").whyTaskDoesNotFit(task, 0.5), HasSubstr("start (0, 0)"));
}

}  // namespace
}  // namespace asc_fish
