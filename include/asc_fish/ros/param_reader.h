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
#include <type_traits>
#include <vector>

#include "asc_fish/core/util/param_errors.h"

namespace asc_fish {

// roscpp reads a double given for an int parameter rounded (`seed: 1.5` becomes 2; in a list it is
// truncated) and a bool in a list of ints as 0 or 1: a typo would run silently with another value.
// Returns empty when the parameter `name`, if set, holds an XML-RPC int (for a list: every entry
// does), else why not ("= 1.5 is a double where an integer is expected"), for "parameter <name> ".
// Every node's int parameters go through here (ParamReader, ServoParamReader).
inline std::string integerTypeProblem(const ros::NodeHandle& pnh, const std::string& name, bool list) {
  XmlRpc::XmlRpcValue v;
  if (!pnh.getParam(name, v)) return {};
  const auto describe = [](XmlRpc::XmlRpcValue& x) {
    std::ostringstream s;
    if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
      s << static_cast<double>(x);
      // 2.0 prints as "2": show that it was written as a double.
      if (s.str().find_first_of(".eEn") == std::string::npos) s << ".0";
      return s.str() + " is a double where an integer is expected";
    }
    s << (static_cast<bool>(x) ? "true" : "false");  // the only other type roscpp takes for an int
    return s.str() + " is a boolean where an integer is expected";
  };
  if (!list) {
    if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return "= " + describe(v);
    return {};
  }
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) return {};
  for (int i = 0; i < v.size(); ++i) {
    if (v[i].getType() == XmlRpc::XmlRpcValue::TypeDouble ||
        v[i].getType() == XmlRpc::XmlRpcValue::TypeBoolean) {
      return "entry " + std::to_string(i) + " = " + describe(v[i]);
    }
  }
  return {};
}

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
    if (!wholeIfInteger<T>(name)) return fallback;
    return value;
  }

  template <typename T>
  T required(const std::string& name) const {
    T value{};
    if (!pnh_.getParam(name, value)) {
      reject(name, pnh_.hasParam(name) ? "has the wrong type" : "is required but not set");
      return T{};
    }
    if (!wholeIfInteger<T>(name)) return T{};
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
  // For an int (or a list of ints) parameter: false, with the problem recorded, when it was given
  // as a double (integerTypeProblem); true for every other type.
  template <typename T>
  bool wholeIfInteger(const std::string& name) const {
    constexpr bool scalar = std::is_integral_v<T> && !std::is_same_v<T, bool>;
    constexpr bool list = std::is_same_v<T, std::vector<int>>;
    if constexpr (scalar || list) {
      const std::string why = integerTypeProblem(pnh_, name, list);
      if (!why.empty()) {
        reject(name, why);
        return false;
      }
    }
    return true;
  }

  ros::NodeHandle pnh_;
  mutable ParamErrors errors_;
  mutable bool refused_ = false;
};

}  // namespace asc_fish
