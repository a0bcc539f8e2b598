#pragma once
// The episode-start marker: how a simulator reset travels down the controller graph in order.
//
// Sim time stays monotonic over a reset (the new episode's first state is stamped one control period
// after the last one), so a stamp alone cannot tell the nodes that an episode began. The simulator
// therefore sets header.frame_id = kEpisodeStartMarker on the first fish/joint_states of every
// episode (frame_id has no meaning for joint states; every other state has it empty). cpg_global
// restarts its CPG on it and marks its command of that tick the same way; sac_compensator copies the
// frame_id of the CPG command onto its compensation (and ends its transition chain); servo_mux with
// restart_on_clock_jump restarts at its safe pose before it takes that CPG command. Being in-band
// (on the very messages each node is triggered by) the marker can never arrive out of order with
// the tick it belongs to, which a separate "episode started" topic could.
#include <std_msgs/Header.h>

namespace asc_fish {

constexpr const char* kEpisodeStartMarker = "episode_start";

inline bool isEpisodeStart(const std_msgs::Header& header) { return header.frame_id == kEpisodeStartMarker; }

}  // namespace asc_fish
