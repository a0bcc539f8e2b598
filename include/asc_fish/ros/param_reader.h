#pragma once
// Reading a node's parameters from its private handle. Every problem (a missing required one, a
// wrong type, a value out of its range) is collected (core ParamErrors) and reading goes on with the
// fallback, so that refuseIfAny() at the end stops the node once, naming every bad parameter and
// its value. reject() records a problem the node finds itself; fail() records one and refuses at
// once, for when reading cannot go on.
#include <ros/ros.h>

#include <exception>
#include <sstream>
#include <stdexcept>
#include <string>

#include "asc_fish/core/util/param_errors.h"

namespace asc_fish {

class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ParamReader {
 public:
  explicit ParamReader(const ros::NodeHandle& pnh) : pnh_(pnh) {}
  ParamReader(const ParamReader&) = delete;
  ParamReader& operator=(const ParamReader&) = delete;
  // A reader whose node forgot refuseIfAny() still refuses, when it goes out of scope (unless an
  // exception is already on its way).
  ~ParamReader() noexcept(false) {
    if (std::uncaught_exceptions() == 0) refuseIfAny();
  }

  template <typename T>
  T get(const std::string& name, const T& fallback) const {
    T value;
    if (!pnh_.getParam(name, value)) {
      if (pnh_.hasParam(name)) reject(name, "has the wrong type");
      return fallback;
    }
    return value;
  }

  template <typename T>
  T required(const std::string& name) const {
    T value{};
    if (!pnh_.getParam(name, value)) {
      reject(name, pnh_.hasParam(name) ? "has the wrong type" : "is required but not set");
      return T{};
    }
    return value;
  }

  // A number within [lo, hi] (finite).
  double inRange(const std::string& name, double fallback, double lo, double hi) const {
    const double v = get<double>(name, fallback);
    if (!(v >= lo && v <= hi)) {
      std::ostringstream msg;
      msg << "= " << v << " is out of range [" << lo << ", " << hi << "]";
      reject(name, msg.str());
      return fallback;
    }
    return v;
  }

  int intInRange(const std::string& name, int fallback, int lo, int hi) const {
    const int v = get<int>(name, fallback);
    if (v < lo || v > hi) {
      std::ostringstream msg;
      msg << "= " << v << " is out of range [" << lo << ", " << hi << "]";
      reject(name, msg.str());
      return fallback;
    }
    return v;
  }

  // Records "parameter <resolved name> <why>" and reads on.
  void reject(const std::string& name, const std::string& why) const {
    errors_.add(name, "parameter " + pnh_.resolveName(name) + " " + why);
  }

  bool ok() const { return errors_.empty(); }

  // Throws ParameterError naming every bad parameter found so far (once: a second call returns).
  void refuseIfAny() const {
    if (errors_.empty() || refused_) return;
    refused_ = true;
    throw ParameterError(errors_.message());
  }

  [[noreturn]] void fail(const std::string& name, const std::string& why) const {
    reject(name, why);
    refuseIfAny();
    throw ParameterError(errors_.message());  // refused already: the same message again
  }

 private:
  ros::NodeHandle pnh_;
  mutable ParamErrors errors_;
  mutable bool refused_ = false;
};

}  // namespace asc_fish
