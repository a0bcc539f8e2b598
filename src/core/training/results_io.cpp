#include "asc_fish/core/training/results_io.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "asc_fish/core/util/atomic_file.h"

namespace asc_fish {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

}  // namespace

double esFitness(const EpisodeMetrics& m) { return m.score; }

std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return v > 0 ? "Infinity" : (v < 0 ? "-Infinity" : "NaN");
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

std::string jsonNumberOrNull(double v) { return std::isfinite(v) ? jsonNumber(v) : "null"; }

YAML::Node readSummaryJson(const std::string& results_dir) {
  const std::string file = (std::filesystem::path(results_dir) / "summary.json").string();
  if (!std::filesystem::exists(file)) {
    throw std::runtime_error("results folder '" + results_dir + "' has no summary.json (train_asc writes it when it ends)");
  }
  try {
    return YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file + ": " + e.what());
  }
}

bool readFinalUsesCompensator(const std::string& results_dir) {
  const YAML::Node summary = readSummaryJson(results_dir);
  const YAML::Node uses = summary["final_uses_compensator"];
  bool value = false;
  if (!uses || !YAML::convert<bool>::decode(uses, value)) {
    throw std::runtime_error((std::filesystem::path(results_dir) / "summary.json").string() +
                             ": 'final_uses_compensator' must be true or false" + (uses ? "" : " (missing)"));
  }
  return value;
}

YAML::Node metricsYaml(const EpisodeMetrics& m) {
  YAML::Node n;
  n["score"] = m.score;
  n["speed_mps"] = m.speed_mps;
  n["energy_j"] = m.energy_j;
  n["energy_per_m"] = std::isfinite(m.energy_per_m) ? m.energy_per_m : 1e300;
  n["deviation_pct"] = m.deviation_pct;
  n["success"] = m.success;
  n["steps"] = m.steps;
  n["duration_s"] = m.duration_s;
  n["progress_m"] = m.progress_m;
  n["total_reward"] = m.total_reward;
  return n;
}

EpisodeMetrics metricsFromYaml(const YAML::Node& n) {
  EpisodeMetrics m;
  m.score = n["score"].as<double>();
  m.speed_mps = n["speed_mps"].as<double>();
  m.energy_j = n["energy_j"].as<double>();
  m.energy_per_m = n["energy_per_m"].as<double>();
  if (m.energy_per_m >= 1e300) m.energy_per_m = INFINITY;
  m.deviation_pct = n["deviation_pct"].as<double>();
  m.success = n["success"].as<bool>();
  m.steps = n["steps"].as<int>();
  m.duration_s = n["duration_s"].as<double>();
  m.progress_m = n["progress_m"].as<double>();
  m.total_reward = n["total_reward"].as<double>();
  return m;
}

std::string metricsJson(const EpisodeMetrics& m) {
  std::ostringstream s;
  s << "{\"speed_mps\": " << jsonNumber(m.speed_mps) << ", \"energy_j\": " << jsonNumber(m.energy_j)
    << ", \"energy_per_m\": " << (std::isfinite(m.energy_per_m) ? jsonNumber(m.energy_per_m) : "null")
    << ", \"deviation_pct\": " << jsonNumber(m.deviation_pct) << ", \"success\": " << (m.success ? "true" : "false")
    << ", \"score\": " << jsonNumber(m.score) << ", \"duration_s\": " << jsonNumber(m.duration_s)
    << ", \"steps\": " << m.steps << "}";
  return s.str();
}

void writeEpisodesCsv(const std::string& path, const std::vector<EpisodeRow>& rows) {
  std::ostringstream s;
  s << "episode,phase,round,module,score,speed_mps,energy_j,energy_per_m,deviation_pct,success,steps,fitness\n"
    << std::setprecision(9);
  for (const EpisodeRow& r : rows) {
    const EpisodeMetrics& m = r.metrics;
    s << r.episode << "," << r.phase << "," << r.round << "," << toString(r.module) << "," << m.score << ","
      << m.speed_mps << "," << m.energy_j << "," << (std::isfinite(m.energy_per_m) ? m.energy_per_m : 1e300) << ","
      << m.deviation_pct << "," << (m.success ? 1 : 0) << "," << m.steps << "," << r.fitness << "\n";
  }
  writeFileAtomically(path, s.str());
}

void writeVerificationCsv(const std::string& path, const std::vector<VerificationRow>& rows) {
  std::ostringstream s;
  s << "phase,world,repeat,success,deviation_pct,energy_per_m,energy_j,speed_mps,score,steps\n" << std::setprecision(9);
  for (const VerificationRow& r : rows) {
    const EpisodeMetrics& m = r.metrics;
    s << r.phase << "," << r.world << "," << r.repeat << "," << (m.success ? 1 : 0) << "," << m.deviation_pct << ","
      << (std::isfinite(m.energy_per_m) ? m.energy_per_m : 1e300) << "," << m.energy_j << "," << m.speed_mps << ","
      << m.score << "," << m.steps << "\n";
  }
  writeFileAtomically(path, s.str());
}

std::vector<EpisodeRow> readEpisodesCsv(const std::string& path, long max_rows) {
  std::vector<EpisodeRow> rows;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line) && static_cast<long>(rows.size()) < max_rows) {
    const auto f = split(line);
    if (f.size() < 12) throw std::runtime_error("checkpoint episodes.csv is truncated");
    EpisodeRow r;
    r.episode = std::stol(f[0]);
    r.phase = f[1];
    r.round = std::stoi(f[2]);
    r.module = f[3] == "cpg" ? Module::kCpg : Module::kCompensator;
    r.metrics.score = std::stod(f[4]);
    r.metrics.speed_mps = std::stod(f[5]);
    r.metrics.energy_j = std::stod(f[6]);
    r.metrics.energy_per_m = std::stod(f[7]);
    r.metrics.deviation_pct = std::stod(f[8]);
    r.metrics.success = f[9] == "1";
    r.metrics.steps = std::stoi(f[10]);
    r.fitness = std::stod(f[11]);
    rows.push_back(r);
  }
  return rows;
}

}  // namespace asc_fish
