// The fit_model command line with an in-memory reader standing in for rosbag: usage errors, a
// missing topic passed through with its name, and a small fit that writes the model and the report.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/sysid/fit_model_cli.h"
#include "asc_fish/core/sim/sim_recording.h"
#include "asc_fish/core/sysid/synthetic_fish.h"
#include "asc_fish/core/sim/world_params.h"

using namespace asc_fish;

namespace {

struct CliRun {
  int code = 0;
  std::string out, err;
};

CliRun run(const std::vector<std::string>& args, const RecordingReader& reader) {
  std::vector<const char*> argv{"fit_model"};
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  CliRun r;
  r.code = fitModelMain(static_cast<int>(argv.size()), argv.data(), reader, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

// Recordings of a fish whose K_p is 10 % low, by name.
RecordingReader hiddenFishReader() {
  auto recordings = std::make_shared<std::map<std::string, Recording>>();
  FishSim nominal(defaultModelPath());
  FishSim hidden(nominal);
  WorldParams truth = worldParamsOf(*nominal.model());
  truth.kp = 3.6;
  applyWorldParams(truth, *nominal.model(), hidden.mutableModel());
  (*recordings)["a.bag"] = simulateRecording(&hidden, fitGaits()[0].gait, 3.0, "a.bag");
  (*recordings)["c.bag"] = simulateRecording(&hidden, unseenGait().gait, 3.0, "c.bag");
  return [recordings](const std::string& path, const RecordingTopics& topics) {
    const auto it = recordings->find(path);
    if (it == recordings->end()) throw RecordingError("bag not found: '" + path + "'");
    Recording r = it->second;
    r.command_topic = topics.command;
    r.pose_topic = topics.pose;
    if (topics.pose != "/fish/odom") r.poses.clear();  // the bag has no such topic
    return r;
  };
}

}  // namespace

TEST(FitModelCli, UsageErrors) {
  const RecordingReader none = [](const std::string& p, const RecordingTopics&) -> Recording {
    throw RecordingError("bag not found: '" + p + "'");
  };
  // Each refusal: status 2, the flag (or what is missing) named first, then the usage.
  const std::vector<std::pair<std::vector<std::string>, std::string>> refused{
      {{}, "fit_model: no recordings given"},
      {{"--bogus", "1", "a.bag"}, "fit_model: unknown argument '--bogus'"},
      {{"--max-evals", "ten", "a.bag"}, "fit_model: --max-evals needs a whole number in [1, 1000000], got 'ten'"},
      {{"--threads", "0", "a.bag"}, "fit_model: --threads needs a whole number in [1, 256], got '0'"},
      {{"--huber", "-1", "a.bag"}, "fit_model: --huber needs a number >= 1e-12, got '-1'"},
      {{"--delays", "0,x", "a.bag"}, "fit_model: --delays needs whole numbers in [0, 100], got 'x'"},
      {{"--horizons", "5,0", "a.bag"}, "fit_model: --horizons needs seconds > 0 or 'none', got '0'"},
      {{"a.bag", "--validate"}, "fit_model: --validate needs a value"},
  };
  for (const auto& [args, why] : refused) {
    const CliRun r = run(args, none);
    EXPECT_EQ(r.code, 2) << why;
    EXPECT_EQ(r.err.rfind(why, 0), 0u) << r.err;
    EXPECT_NE(r.err.find("usage: fit_model"), std::string::npos) << r.err;
  }
  const CliRun help = run({"--help"}, none);
  EXPECT_EQ(help.code, 0);
  EXPECT_EQ(help.out.rfind("usage: fit_model", 0), 0u) << help.out;
  EXPECT_TRUE(help.err.empty()) << help.err;
  const CliRun missing = run({"nowhere.bag"}, none);
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("nowhere.bag"), std::string::npos) << missing.err;
}

TEST(FitModelCli, MissingTopicIsNamed) {
  const CliRun r = run({"--pose-topic", "/tracker/fish", "a.bag"}, hiddenFishReader());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/tracker/fish"), std::string::npos) << r.err;
}

TEST(FitModelCli, BadFreeParameterIsNamed) {
  const CliRun r = run({"--free", "fin.kuta_lift", "a.bag"}, hiddenFishReader());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("fin.kuta_lift"), std::string::npos) << r.err;
}

TEST(FitModelCli, FitsAndWritesModelAndReport) {
  const auto dir = std::filesystem::temp_directory_path() / "asc_fish_fit_model_cli_test";
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "fitted.xml").string();
  const CliRun r = run({"--free", "kp", "--max-evals", "40", "--threads", "1", "--out", out, "--validate", "c.bag", "a.bag"},
                    hiddenFishReader());
  ASSERT_EQ(r.code, 0) << r.err;
  FishSim fitted(out);
  EXPECT_NEAR(worldParamsOf(*fitted.model()).kp, 3.6, 0.036);
  std::ifstream report((dir / "fitted_report.txt").string());
  std::stringstream text;
  text << report.rdbuf();
  EXPECT_NE(text.str().find("Held-out recordings"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("c.bag"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(FitModelCli, BadServoZeroIsNamed) {
  const CliRun r = run({"--free", "zero_joint1:-0.4:0.1", "a.bag"}, hiddenFishReader());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("zero_joint1"), std::string::npos) << r.err;
}
