#pragma once
// FishSim: one MuJoCo model and data of the 5-link fish, stepped one control period at a time.
// It owns mjModel/mjData (RAII), knows the fish's joints and actuators by name, and accounts the
// servo energy. It never asks for a wall clock: time is the simulation's own.
#include <memory>
#include <optional>
#include <string>

#include <mujoco/mujoco.h>

#include "asc_fish/core/episode/tank_walls.h"
#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

// Thrown when a model cannot be loaded or does not have the fish's structure.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// The outcome of one control period.
struct StepStatus {
  bool ok = true;       // false: the simulation diverged (NaN state or a MuJoCo warning)
  std::string message;  // why, when !ok
};

struct FishSimOptions {
  FishSimOptions() = default;
  explicit FishSimOptions(double period) : control_period(period) {}

  double control_period = 0.02;  // s; a whole multiple of the model's timestep
  // Where each servo's zero really is (rad): servo i holds command[i] + servo_zero_offsets[i] (then
  // clamped to its joint's range). A servo mounted or calibrated a little off, the commonest fault
  // of a real fish; zero in every model the controllers are trained on. |offset| <= kJointLimit.
  JointVector servo_zero_offsets = JointVector::Zero();
  // The tank's walls (the rehearsal tank's simulator). The wall is rigid, inelastic and frictionless
  // and acts on the nose (the head frame's origin, the root joints' position): after every physics
  // step a nose past a wall is put back on it and the outward component of the root's velocity is
  // zeroed, so a fish that swims into a wall stops there and may slide along it or turn away. The
  // rest of the body is not kept in (a tail may sweep past a wall the nose is on). None: open water.
  std::optional<TankWalls> walls;
};

class FishSim {
 public:
  using Options = FishSimOptions;

  // Loads an MJCF file. Throws ModelError naming the path and MuJoCo's message.
  explicit FishSim(const std::string& model_path, const Options& options);
  explicit FishSim(const std::string& model_path) : FishSim(model_path, Options{}) {}
  // Loads MJCF from a string (tests, small variants).
  static FishSim fromXmlString(const std::string& xml, const Options& options = Options{});

  FishSim(FishSim&&) noexcept = default;
  FishSim& operator=(FishSim&&) noexcept = default;
  // A copy has its own mjModel and mjData in the same state (worker threads each own one).
  FishSim(const FishSim& other);
  FishSim& operator=(const FishSim&) = delete;

  // Back to the start pose at rest: joints at zero, time and energy at zero.
  void reset(const Pose2D& start = Pose2D{});
  // The whole simulator state (a copy of mjData: positions, velocities, actuator and solver state),
  // so an episode can go on exactly where another stopped. restore() needs a FishSim of the same
  // model structure; it restarts time and energy at zero (an episode's time and energy are its own).
  std::shared_ptr<const mjData> snapshot() const;
  // Throws ModelError when the snapshot is of another model structure.
  void restore(const mjData& snapshot);
  // Applies the servo targets (radians, clamped to the joint limits) for one control period.
  StepStatus step(const JointVector& command);
  // Physics steps so far (since construction, over resets) that ended with the nose put back on a
  // wall (Options::walls); for a node to report that the fish is at a wall.
  long wallContacts() const { return wall_contacts_; }
  const Options& options() const { return options_; }
  FishState observe() const;

  double time() const { return data_->time; }
  double energy() const { return energy_; }
  double controlPeriod() const { return control_period_; }
  int substeps() const { return substeps_; }
  // Body positions of head and links 1..4 (world x, y, yaw), for tf and drawing.
  std::array<Pose2D, kNumJoints + 1> linkPoses() const;

  const mjModel* model() const { return model_.get(); }
  // For changing physical parameters between episodes (applyWorldParams in world_params.h); the
  // structure (bodies, joints, actuators) must stay what lookUpIndices resolved.
  mjModel* mutableModel() { return model_.get(); }
  const mjData* data() const { return data_.get(); }

 private:
  FishSim(MjModelPtr model, const Options& options, const std::string& origin);
  void lookUpIndices(const std::string& origin);
  // Options::walls after one physics step; true when the nose was put back.
  bool keepInTank();

  MjModelPtr model_;
  MjDataPtr data_;
  Options options_;
  double control_period_ = 0.02;
  int substeps_ = 1;
  long wall_contacts_ = 0;
  double energy_ = 0.0;
  // Indices into qpos/qvel/ctrl/actuator_force, resolved once by name.
  int qpos_x_ = 0, qpos_y_ = 0, qpos_yaw_ = 0;
  int qvel_x_ = 0, qvel_y_ = 0, qvel_yaw_ = 0;
  std::array<int, kNumJoints> joint_qpos_{};
  std::array<int, kNumJoints> joint_qvel_{};
  std::array<int, kNumJoints> actuator_{};
  std::array<int, kNumJoints + 1> body_{};
};

// The default model shipped with the package (models/fish.xml in the source tree).
std::string defaultModelPath();

}  // namespace asc_fish
