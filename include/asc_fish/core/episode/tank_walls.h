#pragma once
// TankWalls: the rectangle a real fish (or the rehearsal tank's) swims in, in the world frame of the
// tracker. One type for every place that must keep the fish off a wall: the tank simulator, the
// trainer ending an episode that would leave it, run.launch's geofence, and the check at start that
// the task fits in the tank. The nose is what hits a wall first when swimming forwards, so every
// test is on the nose position that FishState and the tracker give.
#include <Eigen/Core>
#include <string>

#include "asc_fish/core/episode/task.h"

namespace asc_fish {

struct TankWalls {
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;  // m

  // Throws std::invalid_argument naming `what` for a non-finite bound or an empty rectangle.
  void validate(const std::string& what = "tank") const;
  // Distance from p to the nearest wall (m): positive inside, negative outside.
  double clearance(const Eigen::Vector2d& p) const;
  // Inside with at least `margin` (m) to every wall.
  bool contains(const Eigen::Vector2d& p, double margin = 0.0) const { return clearance(p) >= margin; }
  // Which wall is nearest p: "x_min", "x_max", "y_min" or "y_max" (for the messages that name it).
  const char* nearestWall(const Eigen::Vector2d& p) const;
  // The task's start and every target, each with `margin` (m) to the walls, else why not: naming
  // the task, the point, the tank and the margin; empty when it fits.
  std::string whyTaskDoesNotFit(const TaskSpec& task, double margin) const;
};

// "x_min x_max y_min y_max" (m; spaces or commas), as launch files and parameters give it.
// Throws std::invalid_argument naming `what` and the text for anything else.
TankWalls parseTankWalls(const std::string& text, const std::string& what = "tank");
// The same four numbers, as parseTankWalls reads them.
std::string toText(const TankWalls& walls);

}  // namespace asc_fish
