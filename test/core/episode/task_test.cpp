// Task: YAML loading and validation, waypoints reached in turn, episode ends and their reasons.
#include "asc_fish/core/episode/task.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

namespace asc_fish {
namespace {

using ::testing::HasSubstr;
const std::string kConfig = std::string(ASC_FISH_SOURCE_DIR) + "/config/";

TEST(TaskYaml, ShippedTasksLoad) {
  const TaskSpec t1 = loadTaskSpec(kConfig + "task1.yaml");
  EXPECT_EQ(t1.name, "task1");
  ASSERT_EQ(t1.targets.size(), 1u);
  EXPECT_EQ(t1.targets[0], Eigen::Vector2d(4.0, 0.0));
  EXPECT_EQ(t1.start.x, 0.0);
  EXPECT_GT(t1.time_limit, 0.0);
  const TaskSpec t2 = loadTaskSpec(kConfig + "task2.yaml");
  EXPECT_EQ(t2.targets.back(), Eigen::Vector2d(2.5, 2.5));
  const TaskSpec w = loadTaskSpec(kConfig + "task_waypoints.yaml");
  EXPECT_GE(w.targets.size(), 3u);
  EXPECT_LE(w.targets.size(), 4u);
  // Round trip through the writer.
  const TaskSpec back = taskSpecFromYaml(YAML::Load(taskSpecToYaml(w)), "round trip");
  EXPECT_EQ(back.targets, w.targets);
  EXPECT_EQ(back.reward.beta, w.reward.beta);
  // Each paper task names its shipped training config, made absolute next to the task file; a task
  // without one (the tools then train config/train.yaml) has none.
  EXPECT_EQ(t1.train_config, kConfig + "train_track_prior.yaml");
  EXPECT_EQ(t2.train_config, kConfig + "train_track_k01_prior.yaml");
  EXPECT_EQ(w.train_config, "");
  EXPECT_EQ(taskSpecFromYaml(YAML::Load(taskSpecToYaml(t1)), "round trip").train_config, t1.train_config);
}

const char* kGood =
    "name: t\nstart: {x: 0, y: 0, yaw: 0}\ntargets: [[4, 0]]\nreach_radius: 0.1\n"
    "time_limit: 10\nreward: {v_cap: 0.2, beta: 0.05}\n";

std::string errorOf(const std::string& text) {
  try {
    taskSpecFromYaml(YAML::Load(text), "bad.yaml");
  } catch (const TaskError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(TaskYaml, ABadTrainConfigIsRefusedNamingTheKey) {
  EXPECT_THAT(errorOf(std::string(kGood) + "train_config: 3\n"), HasSubstr("key 'train_config' must name"));
  EXPECT_THAT(errorOf(std::string(kGood) + "train_config: [a.yaml]\n"), HasSubstr("key 'train_config' must name"));
  EXPECT_THAT(errorOf(std::string(kGood) + "train_config: \"\"\n"), HasSubstr("key 'train_config' must name"));
  EXPECT_EQ(errorOf(std::string(kGood) + "train_config: x.yaml\n"), "(accepted)");
  // A file that is not there is refused by the loader, naming the key and where it looked.
  const std::string path = ::testing::TempDir() + "task_bad_train_config.yaml";
  std::ofstream(path) << kGood << "train_config: no_such_config.yaml\n";
  try {
    loadTaskSpec(path);
    ADD_FAILURE() << "a missing train_config was accepted";
  } catch (const TaskError& e) {
    EXPECT_THAT(e.what(), HasSubstr("key 'train_config' = 'no_such_config.yaml': no such file"));
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
  std::remove(path.c_str());
}

TEST(TaskYaml, ErrorsNameTheKey) {
  EXPECT_EQ(errorOf(kGood), "(accepted)");
  EXPECT_THAT(errorOf(replace(kGood, "targets: [[4, 0]]\n", "")), HasSubstr("missing key 'targets'"));
  EXPECT_THAT(errorOf(replace(kGood, "x: 0, ", "")), HasSubstr("missing key 'start.x'"));
  EXPECT_THAT(errorOf(replace(kGood, "reach_radius: 0.1", "reach_radius: -1")), HasSubstr("'reach_radius' = -1"));
  EXPECT_THAT(errorOf(replace(kGood, "time_limit: 10", "time_limit: abc")), HasSubstr("'time_limit' is not a number"));
  EXPECT_THAT(errorOf(replace(kGood, "time_limit: 10", "time_limit: .inf")), HasSubstr("'time_limit'"));
  EXPECT_THAT(errorOf(replace(kGood, "[[4, 0]]", "[[4, 0], [1]]")), HasSubstr("'targets[1]'"));
  EXPECT_THAT(errorOf(replace(kGood, "[[4, 0]]", "[]")), HasSubstr("'targets'"));
  EXPECT_THAT(errorOf(replace(kGood, ", beta: 0.05", "")), HasSubstr("'reward.beta'"));
  EXPECT_THAT(errorOf(replace(kGood, "beta: 0.05", "beta: -0.05")), HasSubstr("'reward.beta'"));
  EXPECT_THAT(errorOf(replace(kGood, "v_cap: 0.2", "v_cap: 0")), HasSubstr("'reward.v_cap'"));
  EXPECT_THAT(errorOf(replace(kGood, "reach_radius", "reach_radus")), HasSubstr("unknown key 'reach_radus'"));
  EXPECT_THAT(errorOf(replace(kGood, "[[4, 0]]", "[[0.05, 0]]")), HasSubstr("within reach_radius"));
  EXPECT_THAT(errorOf(replace(kGood, "[[4, 0]]", "[[4, 0], [4.05, 0]]")), HasSubstr("targets[1] is within reach_radius of targets[0]"));
  EXPECT_THAT(errorOf("[1, 2]"), HasSubstr("must be a map"));
  try {
    loadTaskSpec("/nonexistent/task.yaml");
    FAIL();
  } catch (const TaskError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/task.yaml"));
  }
}

TaskSpec waypoints() {
  TaskSpec t;
  t.name = "wp";
  t.targets = {{1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}};
  t.reach_radius = 0.1;
  t.time_limit = 100.0;
  t.reward = {0.22, 0.0};
  return t;
}

FishState at(double time, double x, double y, double yaw, double v = 0.1, double energy = 0.0) {
  FishState s;
  s.time = time;
  s.pose = {x, y, yaw};
  s.v_forward = v;
  s.energy = energy;
  return s;
}

TEST(Task, WaypointsAdvanceInTurnAndTheLastEndsTheEpisode) {
  Task task(waypoints());
  EXPECT_DOUBLE_EQ(task.routeLength(), 3.0);
  EXPECT_DOUBLE_EQ(task.remainingRoute({0.0, 0.0}), 3.0);
  // Half way to the first target, heading along x: scored against target 0.
  TaskStep s = task.update(at(1, 0.5, 0.0, 0.0), 0.1);
  EXPECT_EQ(s.target_index, 0);
  EXPECT_FALSE(s.waypoint_reached);
  EXPECT_NEAR(s.reward.reward, 0.1, 1e-12);
  // Passing near target 1 before target 0 counts for nothing.
  s = task.update(at(2, 1.0, 0.95, 0.0), 0.1);
  EXPECT_EQ(s.target_index, 0);
  EXPECT_FALSE(s.waypoint_reached);
  s = task.update(at(3, 0.95, 0.0, 0.0), 0.1);
  EXPECT_TRUE(s.waypoint_reached);
  EXPECT_EQ(s.target_index, 0);
  EXPECT_FALSE(s.done);
  EXPECT_EQ(task.currentIndex(), 1);
  // Now heading along x is perpendicular to the direction to target 1: no speed reward.
  s = task.update(at(4, 1.0, 0.5, 0.0), 0.1);
  EXPECT_EQ(s.target_index, 1);
  EXPECT_NEAR(s.reward.reward, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(task.remainingRoute({1.0, 0.5}), 1.5);
  s = task.update(at(5, 1.0, 1.05, M_PI / 2), 0.1);
  EXPECT_TRUE(s.waypoint_reached);
  EXPECT_EQ(task.currentIndex(), 2);
  s = task.update(at(6, 0.05, 1.0, M_PI), 0.1);
  EXPECT_TRUE(s.waypoint_reached);
  EXPECT_TRUE(s.done);
  EXPECT_EQ(s.reason, DoneReason::kReachedTarget);
  EXPECT_THROW(task.update(at(7, 0.0, 1.0, M_PI), 0.1), std::logic_error);
  task.reset();
  EXPECT_EQ(task.currentIndex(), 0);
  EXPECT_FALSE(task.done());
}

TEST(Task, CrossingAFinishLineOutsideTheRadiusMissesTheTarget) {
  Task task(waypoints());
  // Beside target 0 (1, 0) but 0.3 m off, past its finish line x = 1: missed, on to target 1.
  TaskStep s = task.update(at(1, 0.9, 0.3, 0.0), 0.1);
  EXPECT_FALSE(s.waypoint_missed);  // not yet across
  s = task.update(at(2, 1.01, 0.3, 0.0), 0.1);
  EXPECT_TRUE(s.waypoint_missed);
  EXPECT_FALSE(s.waypoint_reached);
  EXPECT_FALSE(s.done);
  EXPECT_EQ(task.currentIndex(), 1);
  // Target 1 (1, 1): its leg runs from target 0 along +y; the line is y = 1.
  s = task.update(at(3, 1.0, 0.98, M_PI / 2), 0.1);
  EXPECT_TRUE(s.waypoint_reached);
  // Target 2 (0, 1): leg along -x, line x = 0. Crossing it 0.5 m off ends the episode, no success.
  s = task.update(at(4, -0.01, 1.5, M_PI), 0.1);
  EXPECT_TRUE(s.waypoint_missed);
  EXPECT_TRUE(s.done);
  EXPECT_EQ(s.reason, DoneReason::kPassedTarget);
  EXPECT_STREQ(toString(s.reason), "passed_target");
}

TEST(Task, TimeLimitEndsTheEpisode) {
  TaskSpec spec = waypoints();
  spec.time_limit = 2.0;
  Task task(spec);
  EXPECT_FALSE(task.update(at(1.98, 0.2, 0.0, 0.0), 0.02).done);
  const TaskStep s = task.update(at(2.0, 0.2, 0.0, 0.0), 0.02);
  EXPECT_TRUE(s.done);
  EXPECT_EQ(s.reason, DoneReason::kTimeLimit);
}

TEST(Task, NonFiniteStateEndsTheEpisodeAsDiverged) {
  Task task(waypoints());
  FishState bad = at(1, 0.2, 0.0, 0.0);
  bad.dq(2) = std::numeric_limits<double>::quiet_NaN();
  const TaskStep s = task.update(bad, 0.02);
  EXPECT_TRUE(s.done);
  EXPECT_EQ(s.reason, DoneReason::kDiverged);
  EXPECT_EQ(s.reward.reward, 0.0);
  Task other(waypoints());
  EXPECT_EQ(other.diverge().reason, DoneReason::kDiverged);
  EXPECT_TRUE(other.done());
}

TEST(Task, PowerIsTheEnergyIncrementOverTheTick) {
  TaskSpec spec = waypoints();
  spec.reward = {0.22, 0.5};
  Task task(spec);
  // 0.02 J in 0.02 s: 1 W.
  TaskStep s = task.update(at(0.02, 0.1, 0.0, 0.0, 0.1, 0.02), 0.02);
  EXPECT_NEAR(s.reward.power, 1.0, 1e-12);
  EXPECT_NEAR(s.reward.reward, 0.1 - 0.5, 1e-12);
  // Next tick 0.06 J more: 3 W.
  s = task.update(at(0.04, 0.1, 0.0, 0.0, 0.1, 0.08), 0.02);
  EXPECT_NEAR(s.reward.power, 3.0, 1e-12);
  EXPECT_THROW(task.update(at(0.06, 0.1, 0.0, 0.0), 0.0), std::invalid_argument);
}

TEST(Task, RefusesAnInvalidSpec) {
  TaskSpec spec = waypoints();
  spec.targets.clear();
  EXPECT_THROW(Task{spec}, TaskError);
  spec = waypoints();
  spec.reach_radius = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Task{spec}, TaskError);
  spec = waypoints();
  spec.reward.v_cap = -1.0;
  try {
    Task t(spec);
    FAIL();
  } catch (const TaskError& e) {
    EXPECT_THAT(e.what(), HasSubstr("v_cap"));
  }
}

TEST(Task, EndKeepsTheTicksRewardAndAnEarlierEnd) {
  Task t(loadTaskSpec(kConfig + "task1.yaml"));
  FishState s;
  s.time = 0.02;
  s.v_forward = s.vx_world = 0.2;
  const TaskStep step = t.update(s, 0.02);
  ASSERT_FALSE(step.done);
  const TaskStep ended = t.end(step, DoneReason::kLeftTank);
  EXPECT_TRUE(ended.done);
  EXPECT_EQ(ended.reason, DoneReason::kLeftTank);
  EXPECT_EQ(ended.reward.reward, step.reward.reward);
  EXPECT_EQ(t.doneReason(), DoneReason::kLeftTank);
  EXPECT_EQ(t.diverge().reason, DoneReason::kDiverged) << "diverge() always ends as diverged";
  Task over(t.spec());
  over.diverge();
  EXPECT_EQ(over.end(step, DoneReason::kLeftTank).reason, DoneReason::kDiverged) << "an ended episode keeps its end";
}

}  // namespace
}  // namespace asc_fish
