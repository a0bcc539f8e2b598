#pragma once
// The observation noise of an episode as the ~set_observation_noise service carries it: the one
// place that maps its fields, for the trainer that sends it and the compensator that receives it.
#include <asc_fish/SetObservationNoise.h>

#include "asc_fish/core/sim/episode_world.h"

namespace asc_fish {
namespace noise_msg {

// f(&ObservationNoise::field, &Request::field) for every field the two share: one table that
// both directions read, so a new field is added once.
template <typename F>
void forEachField(F&& f) {
  using Request = SetObservationNoise::Request;
  f(&ObservationNoise::position, &Request::position);
  f(&ObservationNoise::heading, &Request::heading);
  f(&ObservationNoise::speed, &Request::speed);
  f(&ObservationNoise::yaw_rate, &Request::yaw_rate);
  f(&ObservationNoise::joint_angle, &Request::joint_angle);
  f(&ObservationNoise::joint_velocity, &Request::joint_velocity);
}

}  // namespace noise_msg

inline void toRequest(const ObservationNoise& n, std::uint64_t seed, SetObservationNoise::Request* req) {
  noise_msg::forEachField([&](auto mine, auto theirs) { (*req).*theirs = n.*mine; });
  req->seed = seed;
}

// Not validated: the receiver checks (ObservationNoise::validate) and answers with the refusal.
inline ObservationNoise fromRequest(const SetObservationNoise::Request& req) {
  ObservationNoise n;
  noise_msg::forEachField([&](auto mine, auto theirs) { n.*mine = req.*theirs; });
  return n;
}

}  // namespace asc_fish
