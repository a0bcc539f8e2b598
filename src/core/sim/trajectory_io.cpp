#include "asc_fish/core/sim/trajectory_io.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace asc_fish {
namespace {

constexpr int kColumns = 21;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

const char* trajectoryColumns() {
  return "t,x,y,yaw,q1,q2,q3,q4,dq1,dq2,dq3,dq4,tau1,tau2,tau3,tau4,energy,cmd1,cmd2,cmd3,cmd4";
}

std::vector<TrajectorySample> parseTrajectoryCsv(const std::string& text, const std::string& origin) {
  std::istringstream in(text);
  std::string line;
  int line_no = 1;
  if (!std::getline(in, line) || trim(line) != trajectoryColumns()) {
    throw TrajectoryError(origin + ":1: header is not '" + trajectoryColumns() + "'");
  }
  std::vector<TrajectorySample> out;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const std::string where = origin + ":" + std::to_string(line_no) + ": ";
    double v[kColumns];
    std::istringstream fields(line);
    std::string field;
    int n = 0;
    while (std::getline(fields, field, ',')) {
      if (n == kColumns) throw TrajectoryError(where + "more than " + std::to_string(kColumns) + " fields");
      const std::string f = trim(field);
      char* end = nullptr;
      errno = 0;
      v[n] = std::strtod(f.c_str(), &end);
      if (f.empty() || *end != '\0') throw TrajectoryError(where + "field " + std::to_string(n + 1) + " '" + f + "' is not a number");
      if (!std::isfinite(v[n])) throw TrajectoryError(where + "field " + std::to_string(n + 1) + " is not finite");
      ++n;
    }
    if (n != kColumns) {
      throw TrajectoryError(where + std::to_string(n) + " fields, expected " + std::to_string(kColumns));
    }
    TrajectorySample s;
    s.t = v[0];
    s.pose = {v[1], v[2], v[3]};
    for (int j = 0; j < kNumJoints; ++j) {
      s.q(j) = v[4 + j];
      s.dq(j) = v[8 + j];
      s.tau(j) = v[12 + j];
      s.command(j) = v[17 + j];
    }
    s.energy = v[16];
    if (!out.empty() && s.t < out.back().t) throw TrajectoryError(where + "time goes backwards");
    out.push_back(s);
  }
  if (out.empty()) throw TrajectoryError(origin + ": no rows");
  return out;
}

std::vector<TrajectorySample> readTrajectoryCsv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw TrajectoryError(path + ": cannot open");
  std::ostringstream text;
  text << f.rdbuf();
  return parseTrajectoryCsv(text.str(), path);
}

std::size_t sampleIndexAt(const std::vector<TrajectorySample>& samples, double t) {
  if (samples.empty()) throw TrajectoryError("sampleIndexAt: no samples");
  const auto it = std::upper_bound(samples.begin(), samples.end(), t,
                                   [](double time, const TrajectorySample& s) { return time < s.t; });
  return it == samples.begin() ? 0 : static_cast<std::size_t>(it - samples.begin() - 1);
}

}  // namespace asc_fish
