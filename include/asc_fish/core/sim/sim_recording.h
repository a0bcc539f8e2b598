#pragma once
// Recordings made in the simulator, standing in for a real fish: a gait's commands sent every
// control tick, the "tracker" reporting the head pose every tick, the joint angles as a driver
// would report them. System identification is proven on these against a hidden model.
#include <string>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/sysid/recording.h"
#include "asc_fish/core/cpg/travelling_wave.h"

namespace asc_fish {

// Swims gait for `seconds` from rest at `start` in sim (reset first), the servos acting on each
// command delay_ticks ticks after it was sent. Throws std::runtime_error if the simulation diverges.
Recording simulateRecording(FishSim* sim, const TravellingWave& gait, double seconds, const std::string& name,
                            int delay_ticks = 0, const Pose2D& start = Pose2D{});

}  // namespace asc_fish
