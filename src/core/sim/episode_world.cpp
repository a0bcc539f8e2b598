#include "asc_fish/core/sim/episode_world.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace asc_fish {

namespace {
void requireStd(const char* field, double v) {
  if (!std::isfinite(v) || v < 0.0) {
    std::ostringstream m;
    m << "observation_noise." << field << " must be a standard deviation >= 0, got " << v;
    throw std::invalid_argument(m.str());
  }
}
}  // namespace

bool ObservationNoise::isZero() const {
  return position == 0.0 && heading == 0.0 && speed == 0.0 && yaw_rate == 0.0 && joint_angle == 0.0 &&
         joint_velocity == 0.0;
}

void ObservationNoise::validate() const {
  requireStd("position", position);
  requireStd("heading", heading);
  requireStd("speed", speed);
  requireStd("yaw_rate", yaw_rate);
  requireStd("joint_angle", joint_angle);
  requireStd("joint_velocity", joint_velocity);
}

void EpisodeWorld::validate() const {
  params.validate();
  noise.validate();
  if (!std::isfinite(start_offset.x) || !std::isfinite(start_offset.y) || !std::isfinite(start_offset.yaw)) {
    throw std::invalid_argument("start_offset must be finite");
  }
}

EpisodeWorld nominalWorld(const WorldParams& nominal) {
  EpisodeWorld w;
  w.params = nominal;
  w.params.command_delay_ticks = 0;
  return w;
}

FishState noisyObservation(const FishState& s, const ObservationNoise& n, Rng* rng) {
  FishState o = s;
  // Every normal is drawn, even for a zero std, so the stream does not depend on which are zero.
  o.pose.x += n.position * rng->normal();
  o.pose.y += n.position * rng->normal();
  o.pose.yaw += n.heading * rng->normal();
  o.v_forward += n.speed * rng->normal();
  o.v_lateral += n.speed * rng->normal();
  o.yaw_rate += n.yaw_rate * rng->normal();
  for (int j = 0; j < kNumJoints; ++j) o.q(j) += n.joint_angle * rng->normal();
  for (int j = 0; j < kNumJoints; ++j) o.dq(j) += n.joint_velocity * rng->normal();
  const double c = std::cos(o.pose.yaw), si = std::sin(o.pose.yaw);
  o.vx_world = c * o.v_forward - si * o.v_lateral;
  o.vy_world = si * o.v_forward + c * o.v_lateral;
  return o;
}

std::uint64_t mixSeed(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t episodeSeed(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
  // Chained so that (seed, index, stream) and any permutation of it give different words; the
  // constant keeps these streams apart from the ES's (seed, generation, index) noise.
  return mixSeed(mixSeed(mixSeed(seed ^ 0x57A4D0C5EED0F14ULL) ^ index) ^ stream);
}

std::string describe(const EpisodeWorld& w) {
  std::ostringstream o;
  o.precision(6);
  const WorldParams& p = w.params;
  o << "body_fluid=(";
  for (int i = 0; i < kNumFluidCoefficients; ++i) o << (i ? "," : "") << p.body_fluid[i];
  o << ") fin_fluid=(";
  for (int i = 0; i < kNumFluidCoefficients; ++i) o << (i ? "," : "") << p.fin_fluid[i];
  o << ") kp=" << p.kp << " mass_scale=" << p.mass_scale << " inertia_scale=" << p.inertia_scale << " wind=("
    << p.wind[0] << "," << p.wind[1] << "," << p.wind[2] << ") start_offset=(" << w.start_offset.x << ","
    << w.start_offset.y << "," << w.start_offset.yaw << ") delay=" << p.command_delay_ticks;
  return o.str();
}

}  // namespace asc_fish
