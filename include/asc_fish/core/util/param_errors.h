#pragma once
// ParamErrors: the problems found while reading the parameters of a node, so that it refuses once,
// naming every bad parameter, instead of one per start. A parameter keeps its first problem only:
// what follows from it (a required file that is not set cannot be read either) is noise.
#include <string>
#include <utility>
#include <vector>

namespace asc_fish {

class ParamErrors {
 public:
  // Records `message` (e.g. "parameter ~rate = -1 is out of range [0, 10]") against `name`.
  void add(const std::string& name, const std::string& message);

  bool empty() const { return errors_.empty(); }
  std::size_t size() const { return errors_.size(); }
  bool has(const std::string& name) const;
  // The bad parameters' names, in the order they were found.
  std::vector<std::string> names() const;

  // One problem: its message, unchanged; several: "N bad parameters: <first>; <second>; ..." on
  // one line (a launch's FATAL line shows all of them). Empty when there is none.
  std::string message() const;

 private:
  std::vector<std::pair<std::string, std::string>> errors_;  // name, message
};

}  // namespace asc_fish
