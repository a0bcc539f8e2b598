#pragma once
// The observation noise of an episode as the ~set_observation_noise service carries it: the one
// place that maps its fields, for the trainer that sends it and the compensator that receives it.
#include <asc_fish/SetObservationNoise.h>

#include "asc_fish/core/sim/episode_world.h"

namespace asc_fish {

inline void toRequest(const ObservationNoise& n, std::uint64_t seed, SetObservationNoise::Request* req) {
  req->position = n.position;
  req->heading = n.heading;
  req->speed = n.speed;
  req->yaw_rate = n.yaw_rate;
  req->joint_angle = n.joint_angle;
  req->joint_velocity = n.joint_velocity;
  req->seed = seed;
}

// Not validated: the receiver checks (ObservationNoise::validate) and answers with the refusal.
inline ObservationNoise fromRequest(const SetObservationNoise::Request& req) {
  ObservationNoise n;
  n.position = req.position;
  n.heading = req.heading;
  n.speed = req.speed;
  n.yaw_rate = req.yaw_rate;
  n.joint_angle = req.joint_angle;
  n.joint_velocity = req.joint_velocity;
  return n;
}

}  // namespace asc_fish
