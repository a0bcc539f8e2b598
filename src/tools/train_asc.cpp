// Adversarial Structured Control training in process (no ROS): ES on the CPG, then rounds of
// compensator / ES, with progress, atomic checkpoints after each phase, and a results folder.
// Ctrl-C stops at the next generation or episode; running the same command again resumes.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "asc_fish/core/training/asc_trainer.h"
#include "asc_fish/core/training/train_tool.h"
#include "asc_fish/core/training/training_start.h"
#include "asc_fish/core/util/tool_args.h"
#ifdef ASC_FISH_HAVE_MPI
#include <unistd.h>

#include "asc_fish/core/training/mpi_evaluator.h"
#endif

using namespace asc_fish;

namespace {

std::atomic<bool> g_stop{false};
bool g_under_mpi = false;
void onSignal(int) {
  g_stop = true;
#ifdef ASC_FISH_HAVE_MPI
  // Under mpirun a signal usually means the job is being ended (a rank died, or Ctrl-C): say how
  // to go on, with the only output call that is safe here.
  if (g_under_mpi) {
    static const char kMsg[] =
        "train_asc: stopped by a signal (mpirun ends every rank when one dies); run the same command again "
        "to resume after the last finished phase\n";
    [[maybe_unused]] const ssize_t n = write(2, kMsg, sizeof(kMsg) - 1);
  }
#endif
}

const char* kUsage =
    "usage: train_asc --results DIR [--task config/task1.yaml] [--config FILE]\n"
    "                 [--init hand|random|random:N|PARAMS.yaml|RESULTS_DIR] [--seed N] [--threads N]\n"
    "                 [--algorithm sac|ddpg] [--rounds N] [--baseline es|sac] [--search es|scan]\n"
    "                 [--model models/fish.xml] [--randomisation config/randomisation.yaml] [--quiet]\n"
    "  under mpirun (mpirun -np N train_asc ...): each ES generation's candidates are split across the\n"
    "            N ranks (and each rank's --threads); rank 0 prints and writes the results, bit-identical\n"
    "            to the same run without mpirun\n"
    "  --config: the training config (default: the task file's train_config, e.g. config/task1.yaml's\n"
    "            config/train_track_prior.yaml; a task without one trains config/train.yaml)\n"
    "  --init random: a random gait drawn with the training seed; random:N: drawn with seed N;\n"
    "            RESULTS_DIR: fine-tune a finished training (its cpg_params.yaml, policy.bin and last\n"
    "            learner; e.g. --config config/finetune.yaml --model models/tank/kp_minus20.xml)\n"
    "  --baseline es: ES alone with the episode budget of the ASC schedule;\n"
    "  --baseline sac: the compensator alone (no CPG, scale = the joint limit), same budget\n"
    "  --search: phase es0's optimiser (overrides the config's es0_search): es = the paper's mirrored ES,\n"
    "            scan = a structured frequency/lag/amplitude/offset scan, then that ES\n"
    "  --randomisation: train in randomised worlds drawn from this file (overrides the config's\n"
    "            randomisation; docs/robustness.md); verification and the results stay nominal\n";

}  // namespace

int main(int argc, char** argv) {
  std::string task_path = std::string(ASC_FISH_SOURCE_DIR) + "/config/task1.yaml";
  std::string algorithm, baseline, search, randomisation;
  long rounds = -1;
  TrainToolFlags f;
  ToolArgs args("train_asc", kUsage);
  f.addTo(args);
  args.texts({{"--task", &task_path}, {"--algorithm", &algorithm}, {"--baseline", &baseline}, {"--search", &search},
              {"--randomisation", &randomisation}});
  args.integers({{"--rounds", &rounds, 0}});
  f.parse(args, argc, argv);
  if (!baseline.empty() && baseline != "es" && baseline != "sac") {
    args.fail("--baseline must be es or sac, got '" + baseline + "'");
  }
  CandidateSplit* split = nullptr;
  const std::atomic<bool>* stop = &g_stop;
#ifdef ASC_FISH_HAVE_MPI
  std::unique_ptr<MpiEvaluator> mpi;
  if (MpiEvaluator::launchedByMpi()) {
    mpi = std::make_unique<MpiEvaluator>(&argc, &argv, &g_stop);
    g_under_mpi = true;
    split = mpi.get();
    stop = mpi->stopFlag();
    if (mpi->rank() != 0) f.quiet = true;
  }
#else
  if (std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr) {
    std::cerr << "train_asc: started by an MPI launcher, but this train_asc was built without MPI "
                 "(install libopenmpi-dev and rebuild)\n";
    return 2;
  }
#endif
  const bool rank0 = split == nullptr || split->rank() == 0;
  try {
    const TaskSpec task = loadTaskSpec(task_path);
    TrainConfig config = f.loadConfig(&task);
    if (rounds >= 0) config.rounds = static_cast<int>(rounds);
    if (!algorithm.empty()) config.compensator.algorithm = algorithm;
    if (!search.empty()) config.es0_search = search;
    if (!randomisation.empty()) config.randomisation = randomisation;
    config.validate();
    const TrainingStart start = trainingStart(f.init, config.seed);
    CpgParams initial = start.cpg;
    if (!baseline.empty() && !start.from.empty()) {
      args.fail("--baseline " + baseline + " with --init a results folder: a fine-tune's baselines are configs "
                "(config/experiments/finetune_es.yaml, finetune_sac.yaml)");
    }
    // Baselines get the episode budget of the ASC schedule they are compared with.
    const long budget = plannedEpisodes(buildSchedule(config));
    if (baseline == "es") {
      config.rounds = 0;
      config.es0_generations =
          static_cast<int>((budget + episodesPerGeneration(config.es) - 1) / episodesPerGeneration(config.es));
    } else if (baseline == "sac") {
      config.mode = "compensator_only";
      config.compensator_episodes = static_cast<int>(budget);
      config.compensator.action_scale = kJointLimit;
      initial.amplitude.setZero();
      initial.offset.setZero();
    }
    config.validate();
    FishSim sim(f.model);
    AscTrainer trainer(sim, task, config, initial, f.results, start.from);
#ifdef ASC_FISH_HAVE_MPI
    if (mpi) {
      // Every rank read the same checkpoint (or none) before any can write the next one.
      mpi->requireAgreement(trainer.completedPhases(), "the phases already done");
      mpi->requireAgreement(trainer.episodes(), "the episodes already done");
      trainer.setCandidateSplit(mpi.get());
    }
#endif
    const long total = plannedEpisodes(trainer.phases());
    if (rank0 && split) {
      std::printf("train_asc: MPI: %d ranks x %d threads share each ES generation\n", split->size(), config.threads);
    }
    if (rank0) std::printf("train_asc: task %s, %zu phases, %ld training episodes planned, %d threads, seed %lu -> %s\n",
                task.name.c_str(), trainer.phases().size(), total, config.threads,
                static_cast<unsigned long>(config.seed), f.results.c_str());
    if (rank0 && !start.from.empty()) {
      std::printf("train_asc: fine-tuning %s: its CPG%s\n", start.from.dir.c_str(),
                  start.from.compensating ? " and its compensator" : " (its final controller is the CPG alone)");
    }
    if (rank0 && trainer.resumed()) {
      std::printf("train_asc: resuming after phase %d of %zu (%ld episodes done)\n", trainer.completedPhases(),
                  trainer.phases().size(), trainer.episodes());
    }
    std::fflush(stdout);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    auto progress = [&](const TrainerProgress& p) {
      if (f.quiet) return;
      std::printf("%s\n", progressLine(p).c_str());
      std::fflush(stdout);
    };
    const bool done = trainer.run(progress, stop);
#ifdef ASC_FISH_HAVE_MPI
    if (mpi && std::getenv("ASC_FISH_MPI_TIMING") != nullptr) {
      // For docs/mpi.md's model: the claims and exchanges as they ran (communication plus waiting
      // for the slowest rank), this rank's share of the candidates, then the communication alone.
      const double in_run = mpi->exchangeSeconds(), claiming = mpi->claimSeconds();
      const long generations = mpi->exchanges(), claims = mpi->claims(), mine = mpi->claimedInRun();
      const double alone = mpi->timeGeneration(episodesPerGeneration(config.es), 2000);
      std::printf("train_asc: MPI timing: rank %d evaluated %ld candidates; %ld exchanges took %.4f s in the run "
                  "(%.1f us each), %ld claims %.4f s (%.1f us each); one generation's communication alone %.1f us\n",
                  mpi->rank(), mine, generations, in_run, generations > 0 ? 1e6 * in_run / generations : 0.0, claims,
                  claiming, claims > 0 ? 1e6 * claiming / claims : 0.0, 1e6 * alone);
      std::fflush(stdout);
    }
#endif
    if (!rank0) return done ? 0 : 3;
    if (!done) {
      std::printf("train_asc: stopped after phase %d; run the same command again to resume\n",
                  trainer.completedPhases());
      return 3;
    }
    std::printf("train_asc: done: %ld episodes; results in %s (summary.json, episodes.csv, cpg_params.yaml)\n",
                trainer.episodes(), f.results.c_str());
    printSummary(f.results);
  } catch (const std::exception& e) {
#ifdef ASC_FISH_HAVE_MPI
    // The other ranks would wait for this one at the next exchange: end them all.
    if (mpi) mpi->abort("train_asc: rank " + std::to_string(mpi->rank()) + ": " + e.what(), 1);
#endif
    std::cerr << "train_asc: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
