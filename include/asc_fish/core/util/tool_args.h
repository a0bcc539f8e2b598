#pragma once
// The command line of a ROS-free tool (src/tools): a table of its flags, each value read and
// checked here, so every tool refuses a bad argument the same way: "<tool>: <why>" and the tool's
// usage on stderr, exit status 2 (the tools' documented usage-error status). --help and -h print
// the usage on stdout and exit 0. Flags may come in any order; a later one overrides an earlier.
//
//   ToolArgs args("train_asc", kUsage);
//   args.texts({{"--results", &results}, {"--task", &task}});
//   args.integers({{"--seed", &seed, 0}, {"--threads", &threads, 1, 64}});
//   args.switches({{"--quiet", &quiet}});
//   args.parse(argc, argv);
//   if (results.empty()) args.fail("--results DIR is required");
#include <initializer_list>
#include <iosfwd>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace asc_fish {

class ToolArgs {
 public:
  struct Text {
    const char* flag;
    std::string* out;
  };
  // A whole number in [lo, hi] ("<flag> needs a whole number >= lo, got 'v'").
  struct Integer {
    const char* flag;
    long* out;
    long lo = std::numeric_limits<long>::min();
    long hi = std::numeric_limits<long>::max();
  };
  // A finite number in [lo, hi] ("<flag> needs a number >= lo, got 'v'").
  struct Number {
    const char* flag;
    double* out;
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
  };
  // Two numbers MIN,MAX with MIN <= MAX.
  struct Range {
    const char* flag;
    std::pair<double, double>* out;
  };
  // A flag without a value: sets *out to true.
  struct Switch {
    const char* flag;
    bool* out;
  };
  // A flag that may be given more than once: each value is appended.
  struct List {
    const char* flag;
    std::vector<std::string>* out;
  };

  ToolArgs(std::string tool, std::string usage);

  void texts(std::initializer_list<Text> flags);
  void integers(std::initializer_list<Integer> flags);
  void numbers(std::initializer_list<Number> flags);
  void ranges(std::initializer_list<Range> flags);
  void switches(std::initializer_list<Switch> flags);
  void lists(std::initializer_list<List> flags);
  // The words that are not flags (a tool's files, e.g. fit_model's bags) go to *out; without this
  // such a word is refused as an unknown argument.
  void positionals(std::vector<std::string>* out) { positionals_ = out; }
  // For a tool roslaunch may start: parse() passes over roslaunch's own `__name:=` / `__log:=`
  // (any `__key:=value`) instead of refusing them as unknown.
  void skipRosRemappings() { skip_ros_remappings_ = true; }

  // Reads argv[1..argc-1] into the flags' outputs; refuses (fail) a flag not in the table, a
  // missing value ("<flag> needs a value") and a value out of its bounds.
  void parse(int argc, const char* const* argv) const;
  // The same for a tool that returns its status instead of exiting (fit_model's, tested in
  // process): -1 to go on; 0 after --help (the usage on `out`); 2 after a refusal (on `err`).
  int parse(int argc, const char* const* argv, std::ostream& out, std::ostream& err) const;

  // "<tool>: <why>" and the usage on stderr; exit status 2.
  [[noreturn]] void fail(const std::string& why) const;
  // The same on `err`, for a tool that returns its status: returns 2.
  int fail(const std::string& why, std::ostream& err) const;

 private:
  void parseOne(const std::string& flag, const std::string& value) const;

  std::string tool_, usage_;
  std::vector<Text> texts_;
  std::vector<Integer> integers_;
  std::vector<Number> numbers_;
  std::vector<Range> ranges_;
  std::vector<Switch> switches_;
  std::vector<List> lists_;
  std::vector<std::string>* positionals_ = nullptr;
  bool skip_ros_remappings_ = false;
};

// The whole of s as a finite number / a whole number (strtod alone accepts "7x" as 7), for a tool
// that checks its values itself.
bool parseDouble(const std::string& s, double* v);
bool parseLong(const std::string& s, long* v);

// "a,b,,c" -> {"a", "b", "c"}: a flag's comma-separated list (empty items dropped).
std::vector<std::string> splitList(const std::string& comma_separated);

}  // namespace asc_fish
