#include "asc_fish/core/episode/robustness_grid.h"

#include <cmath>
#include <cstdio>

namespace asc_fish {

namespace {
constexpr double kPi = 3.14159265358979323846;

std::string pct(double scale) {
  char b[16];
  std::snprintf(b, sizeof b, "%+d%%", static_cast<int>(std::lround((scale - 1.0) * 100.0)));
  return b;
}
}  // namespace

std::vector<NamedWorld> robustnessGrid(const WorldParams& nominal_params, const ObservationNoise& noise) {
  const EpisodeWorld nominal = nominalWorld(nominal_params);
  std::vector<NamedWorld> grid;
  grid.push_back({"nominal", "nominal", nominal});
  for (double s : {0.8, 1.2}) {
    for (int cls = 0; cls < 3; ++cls) {  // body, fin, both
      EpisodeWorld w = nominal;
      for (int i = 0; i < kNumFluidCoefficients; ++i) {
        if (cls != 1) w.params.body_fluid[i] *= s;
        if (cls != 0) w.params.fin_fluid[i] *= s;
      }
      const char* what = cls == 0 ? "body" : cls == 1 ? "fin" : "all";
      grid.push_back({"fluid", std::string("fluid_") + what + "_" + pct(s), w});
    }
  }
  for (double s : {0.75, 1.25}) {
    EpisodeWorld w = nominal;
    w.params.kp *= s;
    grid.push_back({"kp", "kp_" + pct(s), w});
  }
  for (double s : {0.9, 1.1}) {
    EpisodeWorld w = nominal;
    w.params.mass_scale *= s;
    w.params.inertia_scale *= s;
    grid.push_back({"mass", "mass_inertia_" + pct(s), w});
  }
  for (double speed : {0.015, 0.03}) {
    for (int d = 0; d < 360; d += 45) {
      EpisodeWorld w = nominal;
      w.params.wind[0] += speed * std::cos(d * kPi / 180.0);
      w.params.wind[1] += speed * std::sin(d * kPi / 180.0);
      char name[48];
      std::snprintf(name, sizeof name, "current_%.1fcm_%ddeg", speed * 100.0, d);
      grid.push_back({"current", name, w});
    }
  }
  for (int deg : {-10, -5, 5, 10}) {
    EpisodeWorld w = nominal;
    w.start_offset.yaw = deg * kPi / 180.0;
    grid.push_back({"heading", "heading_" + std::string(deg > 0 ? "+" : "") + std::to_string(deg) + "deg", w});
  }
  for (int d : {1, 2}) {
    EpisodeWorld w = nominal;
    w.params.command_delay_ticks = d;
    grid.push_back({"delay", "delay_" + std::to_string(d) + "tick", w});
  }
  for (int s = 1; s <= 3; ++s) {
    EpisodeWorld w = nominal;
    w.noise = noise;
    w.noise_seed = episodeSeed(0, static_cast<std::uint64_t>(s), 2);
    grid.push_back({"noise", "obs_noise_seed" + std::to_string(s), w});
  }
  return grid;
}

}  // namespace asc_fish
