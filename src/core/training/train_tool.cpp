#include "asc_fish/core/training/train_tool.h"

#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "asc_fish/core/sim/fish_sim.h"

namespace asc_fish {
namespace {

std::string minutesAndSeconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%d:%02d", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  return buf;
}

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

}  // namespace

std::string progressLine(const TrainerProgress& p) {
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "[%s] phase %d/%d %-6s round %d  episode %4ld/%ld  score %+.4f  speed %.3f m/s  energy %6.2f J"
                "  elapsed %s  ETA %s",
                toString(p.phase->module), p.phase_index + 1, p.num_phases, p.phase->name.c_str(), p.phase->round,
                p.episode, p.total_episodes, p.score, p.speed_mps, p.energy_j, minutesAndSeconds(p.elapsed_s).c_str(),
                minutesAndSeconds(p.eta_s).c_str());
  return buf;
}

void overrideSeedAndThreads(TrainConfig& config, long seed, long threads) {
  if (seed >= 0) config.setSeed(static_cast<std::uint64_t>(seed));
  if (threads > 0) config.setThreads(static_cast<int>(threads));
}

std::string trainConfigOf(const TaskSpec& task) {
  return task.train_config.empty() ? std::string(ASC_FISH_SOURCE_DIR) + "/config/train.yaml" : task.train_config;
}

TrainToolFlags::TrainToolFlags() : model(defaultModelPath()) {}

void TrainToolFlags::addTo(ToolArgs& args) {
  args.texts({{"--config", &config}, {"--init", &init}, {"--results", &results}, {"--model", &model}});
  args.integers({{"--seed", &seed, 0}, {"--threads", &threads, 1}});
  args.switches({{"--quiet", &quiet}});
}

void TrainToolFlags::parse(const ToolArgs& args, int argc, const char* const* argv) {
  args.parse(argc, argv);
  if (results.empty()) args.fail("--results DIR is required");
}

TrainConfig TrainToolFlags::loadConfig(const TaskSpec* task) const {
  TrainConfig c = loadTrainConfig(!config.empty() ? config : task ? trainConfigOf(*task) : trainConfigOf(TaskSpec{}));
  overrideSeedAndThreads(c, seed, threads);
  return c;
}

const std::atomic<bool>* stopOnSignals() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  return &g_stop;
}

void printPartProgress(const char* part, int index, int count, const TrainerProgress& p) {
  std::printf("[%s %d/%d] [%s] phase %d/%d %-6s episode %4ld/%ld  score %+.4f  speed %.3f m/s  energy %6.2f J\n", part,
              index + 1, count, toString(p.phase->module), p.phase_index + 1, p.num_phases, p.phase->name.c_str(),
              p.episode, p.total_episodes, p.score, p.speed_mps, p.energy_j);
  std::fflush(stdout);
}

int reportStopped(const char* tool) {
  std::printf("%s: stopped; run the same command again to resume\n", tool);
  return 3;
}

void printSummary(const std::string& results) {
  std::ifstream summary(results + "/summary.json");
  std::cout << summary.rdbuf();
}

}  // namespace asc_fish
