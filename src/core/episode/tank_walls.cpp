#include "asc_fish/core/episode/tank_walls.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "asc_fish/core/util/to_text.h"

namespace asc_fish {

void TankWalls::validate(const std::string& what) const {
  for (double v : {x_min, x_max, y_min, y_max}) {
    if (!std::isfinite(v)) throw std::invalid_argument(what + " = '" + toText(*this) + "' must be four finite numbers (m)");
  }
  if (!(x_min < x_max) || !(y_min < y_max)) {
    throw std::invalid_argument(what + " = '" + toText(*this) + "' must be 'x_min x_max y_min y_max' with x_min < x_max and y_min < y_max");
  }
}

double TankWalls::clearance(const Eigen::Vector2d& p) const {
  return std::min({p.x() - x_min, x_max - p.x(), p.y() - y_min, y_max - p.y()});
}

const char* TankWalls::nearestWall(const Eigen::Vector2d& p) const {
  const double d[4] = {p.x() - x_min, x_max - p.x(), p.y() - y_min, y_max - p.y()};
  static const char* const kNames[4] = {"x_min", "x_max", "y_min", "y_max"};
  return kNames[std::min_element(d, d + 4) - d];
}

std::string TankWalls::whyTaskDoesNotFit(const TaskSpec& task, double margin) const {
  std::vector<std::pair<std::string, Eigen::Vector2d>> points{{"start", Eigen::Vector2d(task.start.x, task.start.y)}};
  for (std::size_t i = 0; i < task.targets.size(); ++i) points.emplace_back("target " + std::to_string(i + 1), task.targets[i]);
  for (const auto& [name, p] : points) {
    if (!contains(p, margin)) {
      return "task " + task.name + "'s " + name + " (" + toText(p.x()) + ", " + toText(p.y()) + ") is not inside the tank '" +
             toText(*this) + "' with " + toText(margin) + " m to every wall (it needs a larger tank)";
    }
  }
  return "";
}

TankWalls parseTankWalls(const std::string& text, const std::string& what) {
  std::string spaced = text;
  std::replace(spaced.begin(), spaced.end(), ',', ' ');
  std::istringstream in(spaced);
  std::vector<double> v;
  std::string word;
  bool numbers = true;
  while (in >> word) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(word, &used));
      numbers = numbers && used == word.size();  // "4m" is not a number of metres
    } catch (const std::exception&) {
      numbers = false;
    }
  }
  if (!numbers || v.size() != 4) {
    throw std::invalid_argument(what + " = '" + text + "' must be four numbers 'x_min x_max y_min y_max' (m)");
  }
  TankWalls w{v[0], v[1], v[2], v[3]};
  w.validate(what);
  return w;
}

std::string toText(const TankWalls& w) {
  return toText(w.x_min) + " " + toText(w.x_max) + " " + toText(w.y_min) + " " + toText(w.y_max);
}

}  // namespace asc_fish
