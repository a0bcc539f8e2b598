#pragma once
// Stopped: a stop request (~stop, a shutdown) ended work in flight that is not an episode's own
// (a real fish's wait for the operator, a swim back). Nothing of it counts: Trainer::run ends the
// run as stopped, its unfinished phase dropped, as when the stop comes between two episodes.
#include <stdexcept>

namespace asc_fish {

class Stopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace asc_fish
