#pragma once
// Reading a node's parameters from its private handle: a missing required one or a value out of its
// range stops the node with a message naming the parameter and the bad value.
#include <ros/ros.h>

#include <sstream>
#include <stdexcept>
#include <string>

namespace asc_fish {

class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ParamReader {
 public:
  explicit ParamReader(const ros::NodeHandle& pnh) : pnh_(pnh) {}

  template <typename T>
  T get(const std::string& name, const T& fallback) const {
    T value;
    if (!pnh_.getParam(name, value)) {
      if (pnh_.hasParam(name)) fail(name, "has the wrong type");
      return fallback;
    }
    return value;
  }

  template <typename T>
  T required(const std::string& name) const {
    T value;
    if (!pnh_.getParam(name, value)) {
      fail(name, pnh_.hasParam(name) ? "has the wrong type" : "is required but not set");
    }
    return value;
  }

  // A number within [lo, hi] (finite).
  double inRange(const std::string& name, double fallback, double lo, double hi) const {
    const double v = get<double>(name, fallback);
    if (!(v >= lo && v <= hi)) {
      std::ostringstream msg;
      msg << "= " << v << " is out of range [" << lo << ", " << hi << "]";
      fail(name, msg.str());
    }
    return v;
  }

  int intInRange(const std::string& name, int fallback, int lo, int hi) const {
    const int v = get<int>(name, fallback);
    if (v < lo || v > hi) {
      std::ostringstream msg;
      msg << "= " << v << " is out of range [" << lo << ", " << hi << "]";
      fail(name, msg.str());
    }
    return v;
  }

  [[noreturn]] void fail(const std::string& name, const std::string& why) const {
    throw ParameterError("parameter " + pnh_.resolveName(name) + " " + why);
  }

 private:
  ros::NodeHandle pnh_;
};

}  // namespace asc_fish
