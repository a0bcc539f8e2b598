// ES over MPI, end to end through the program users run: `mpirun -np N train_asc` must give the
// threaded run's results byte for byte for any N (an uneven split included), and a rank that dies
// must end the job (never hang) with a checkpoint from which the same command resumes to the same
// result. CI runs as root, hence --allow-run-as-root, and has two cores, hence --oversubscribe.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#ifdef ASC_FISH_HAVE_MPI
#include "asc_fish/core/training/mpi_evaluator.h"
#endif

namespace fs = std::filesystem;

namespace {

const std::string kTrainAsc = ASC_FISH_TRAIN_ASC;
const std::string kMpiexec = ASC_FISH_MPIEXEC;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A tiny schedule with every kind of phase (es0 2 x 5, sac1 2, es1 2 x 5 episodes) on a short task.
std::string writeInputs(const std::string& dir) {
  fs::create_directories(dir);
  std::ofstream(dir + "/task.yaml") << "name: short\nstart: {x: 0.0, y: 0.0, yaw: 0.0}\ntargets: [[0.6, 0.0]]\n"
                                       "reach_radius: 0.1\ntime_limit: 6.0\nreward: {v_cap: 0.22, beta: 0.05}\n";
  std::ofstream(dir + "/train.yaml") << "rounds: 1\nes0_generations: 2\nes_generations: 2\ncompensator_episodes: 2\n"
                                        "seed: 3\nthreads: 1\nes: {population: 4}\n"
                                        "compensator: {update_after: 64, batch_size: 32}\n";
  return "--task " + dir + "/task.yaml --config " + dir + "/train.yaml --quiet";
}

std::string mpirun(int ranks) {
  return kMpiexec + " --allow-run-as-root --oversubscribe -np " + std::to_string(ranks) + " ";
}

// The output of the last run(), kept for the failure message: a failure once seen only in CI
// (an exit code with nothing else) must say why the next time.
std::string lastLog() { return ::testing::TempDir() + "mpi_train_asc_last.log"; }

int run(const std::string& command) {
  const int rc = std::system((command + " > " + lastLog() + " 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string lastOutput() { return "\n--- its output:\n" + slurp(lastLog()); }

// Whether pid is a descendant of ancestor, following the parent ids of /proc/<pid>/stat.
bool descendsFrom(pid_t pid, pid_t ancestor) {
  for (int depth = 0; depth < 16 && pid > 1; ++depth) {
    const std::string stat = slurp("/proc/" + std::to_string(pid) + "/stat");
    const auto close = stat.rfind(')');
    if (close == std::string::npos) return false;
    std::istringstream rest(stat.substr(close + 2));
    char state = 0;
    pid_t parent = 0;
    rest >> state >> parent;
    if (parent == ancestor) return true;
    pid = parent;
  }
  return false;
}

void expectSameResults(const std::string& a, const std::string& b) {
  for (const char* f : {"episodes.csv", "cpg_params.yaml", "policy.bin", "final/trajectory.csv"}) {
    const std::string fa = slurp(a + "/" + f), fb = slurp(b + "/" + f);
    EXPECT_FALSE(fa.empty()) << f;
    EXPECT_TRUE(fa == fb) << f << " differs between " << a << " and " << b;
  }
}

class MpiTrainAsc : public ::testing::Test {
 protected:
  void SetUp() override {
    if (kMpiexec.empty()) GTEST_SKIP() << "built without MPI (libopenmpi-dev)";
    base_ = ::testing::TempDir() + "mpi_train_asc";
    fs::remove_all(base_);
    args_ = writeInputs(base_);
    reference_ = base_ + "/threads2";
    ASSERT_EQ(run(kTrainAsc + " " + args_ + " --threads 2 --results " + reference_), 0) << lastOutput();
  }
  std::string base_, args_, reference_;
};

}  // namespace

TEST_F(MpiTrainAsc, AnyNumberOfRanksGivesTheThreadedRunBitForBit) {
  for (int ranks : {2, 3}) {
    const std::string dir = base_ + "/ranks" + std::to_string(ranks);
    ASSERT_EQ(run(mpirun(ranks) + kTrainAsc + " " + args_ + " --threads 1 --results " + dir), 0) << ranks << lastOutput();
    expectSameResults(reference_, dir);
    // Only rank 0 writes: no other rank's scratch file is left behind.
    for (const auto& e : fs::directory_iterator(dir + "/checkpoint")) {
      EXPECT_EQ(e.path().filename().string().find("rank"), std::string::npos) << e.path();
    }
  }
  // Ranks and threads combine.
  const std::string dir = base_ + "/ranks2_threads2";
  ASSERT_EQ(run(mpirun(2) + kTrainAsc + " " + args_ + " --threads 2 --results " + dir), 0) << lastOutput();
  expectSameResults(reference_, dir);
}

TEST_F(MpiTrainAsc, ARankThatDiesEndsTheRunAndTheCheckpointResumesIt) {
  const std::string dir = base_ + "/killed";
  const std::string command = mpirun(2) + kTrainAsc + " " + args_ + " --threads 1 --results " + dir;
  const pid_t launcher = fork();
  ASSERT_GE(launcher, 0);
  if (launcher == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + command + " > /dev/null 2>&1").c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill rank 1 the moment the first phase's checkpoint exists. It is found first, among this test's
  // own descendants by the rank MPI gave it: the rest of this tiny run takes a fraction of a second,
  // less than one scan of /proc on a busy machine.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  pid_t victim = -1;
  while (victim < 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    for (const auto& e : fs::directory_iterator("/proc")) {
      const std::string pid = e.path().filename().string();
      if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
      if (!descendsFrom(std::stoi(pid), launcher)) continue;
      const std::string env = slurp(e.path().string() + "/environ");
      if (env.find(std::string("OMPI_COMM_WORLD_RANK=1") + '\0') != std::string::npos &&
          slurp(e.path().string() + "/cmdline").find("train_asc") != std::string::npos) {
        victim = std::stoi(pid);
      }
    }
  }
  ASSERT_GT(victim, 0) << "rank 1 was not found running";
  while (!fs::exists(dir + "/checkpoint/state.yaml") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(fs::exists(dir + "/checkpoint/state.yaml")) << "no checkpoint within 120 s";
  ASSERT_EQ(kill(victim, SIGKILL), 0) << "rank 1 ended before it could be killed after the first checkpoint";
  // The job ends by itself, with an error, well before any run of this size would finish twice.
  int status = 0;
  pid_t done = 0;
  const auto end_by = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while ((done = waitpid(launcher, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() < end_by) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (done == 0) {
    kill(launcher, SIGKILL);
    waitpid(launcher, &status, 0);
    FAIL() << "the job hung after rank 1 died";
  }
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0) << "the job did not report the dead rank";
  EXPECT_FALSE(fs::exists(dir + "/summary.json")) << "rank 1 died too late to test anything";
  // The same command resumes from the checkpoint and ends exactly as the uninterrupted run.
  ASSERT_EQ(run(command), 0) << lastOutput();
  expectSameResults(reference_, dir);
}

// Compensator collectors (compensator_collectors: 2): every rank runs the batch's episodes itself,
// so the ranks' learners stay the same and the run is the threaded one's.
TEST_F(MpiTrainAsc, CompensatorCollectorsGiveTheThreadedRunForAnyNumberOfRanks) {
  std::ofstream(base_ + "/collectors.yaml") << slurp(base_ + "/train.yaml") << "compensator_collectors: 2\n";
  const std::string args = "--task " + base_ + "/task.yaml --config " + base_ + "/collectors.yaml --quiet";
  const std::string threaded = base_ + "/collectors_threads2", ranks = base_ + "/collectors_ranks2";
  ASSERT_EQ(run(kTrainAsc + " " + args + " --threads 2 --results " + threaded), 0) << lastOutput();
  ASSERT_EQ(run(mpirun(2) + kTrainAsc + " " + args + " --threads 1 --results " + ranks), 0) << lastOutput();
  expectSameResults(threaded, ranks);
  EXPECT_FALSE(slurp(threaded + "/episodes.csv") == slurp(reference_ + "/episodes.csv")) << "the collectors did nothing";
}

#ifdef ASC_FISH_HAVE_MPI
namespace {

// The metrics a fake episode of candidate i in generation g gives: awkward values included (a
// negative zero, a NaN, a denormal), which an exchange through arithmetic would not keep.
asc_fish::EpisodeMetrics fakeEpisode(int i, int g) {
  asc_fish::EpisodeMetrics m;
  m.score = i == 0 ? -0.0 : std::ldexp(1.0 + i, -g) / 3.0;
  m.total_reward = i == 1 ? std::nan("") : -1.0 / (i + 1);
  m.speed_mps = 4.9e-324 * i;
  m.energy_j = 1e300 * g;
  m.success = i % 2 == 0;
  m.steps = 1000 * g + i;
  m.waypoints_reached = i % 3;
  m.reason = asc_fish::DoneReason::kTimeLimit;
  return m;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(a)) == 0; }

std::string selfPath() { return fs::read_symlink("/proc/self/exe").string(); }

}  // namespace

// Dynamic assignment, through MpiEvaluator itself: rank 1 takes 20 ms per candidate, rank 0 none,
// each with 2 threads claiming at once. Rank 0 must end up with most of the candidates (a static
// split would give each rank half), and every rank must hold every candidate's metrics bit for bit
// after each exchange (the exchange refuses a generation with a candidate missing or taken twice).
// ctest starts this test on its own; it reruns itself under mpirun, where it does the work.
TEST(MpiClaims, ASlowRankTakesFewerCandidatesAndEveryRankGetsEveryResultBitForBit) {
  if (kMpiexec.empty()) GTEST_SKIP() << "built without MPI (libopenmpi-dev)";
  if (!asc_fish::MpiEvaluator::launchedByMpi()) {
    const std::string log = ::testing::TempDir() + "mpi_claims.log";
    const int rc = std::system((mpirun(2) + selfPath() + " --gtest_filter=MpiClaims.* > " + log + " 2>&1").c_str());
    EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << slurp(log);
    return;
  }
  asc_fish::MpiEvaluator mpi(nullptr, nullptr, nullptr);
  constexpr int kCandidates = 12, kGenerations = 3;
  for (int g = 0; g < kGenerations; ++g) {
    std::vector<asc_fish::EpisodeMetrics> metrics(kCandidates);
    mpi.beginGeneration(kCandidates);
    auto work = [&] {
      for (int i = mpi.claim(); i >= 0; i = mpi.claim()) {
        metrics[i] = fakeEpisode(i, g);
        if (mpi.rank() == 1) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    };
    std::thread other(work);
    work();
    other.join();
    ASSERT_NO_THROW(mpi.exchange(metrics)) << "rank " << mpi.rank();
    for (int i = 0; i < kCandidates; ++i) {
      const asc_fish::EpisodeMetrics want = fakeEpisode(i, g);
      EXPECT_TRUE(sameBits(metrics[i].score, want.score) && sameBits(metrics[i].total_reward, want.total_reward) &&
                  sameBits(metrics[i].speed_mps, want.speed_mps) && sameBits(metrics[i].energy_j, want.energy_j))
          << "rank " << mpi.rank() << ", generation " << g << ", candidate " << i;
      EXPECT_EQ(metrics[i].success, want.success);
      EXPECT_EQ(metrics[i].steps, want.steps);
      EXPECT_EQ(metrics[i].waypoints_reached, want.waypoints_reached);
      EXPECT_EQ(metrics[i].reason, want.reason);
    }
  }
  const long half = kCandidates * kGenerations / 2;
  if (mpi.rank() == 0) {
    EXPECT_GT(mpi.claimedInRun(), half) << "the fast rank took no more than a static share";
  } else {
    EXPECT_LT(mpi.claimedInRun(), half) << "the slow rank took no less than a static share";
  }
}
#endif
