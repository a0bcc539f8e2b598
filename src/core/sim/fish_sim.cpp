#include "asc_fish/core/sim/fish_sim.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace asc_fish {
namespace {

constexpr const char* kBodyNames[kNumJoints + 1] = {"head", "link1", "link2", "link3", "link4"};
constexpr const char* kActuatorNames[kNumJoints] = {"servo1", "servo2", "servo3", "servo4"};

int requireId(const mjModel* m, mjtObj type, const char* name, const std::string& origin) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) {
    throw ModelError("fish model " + origin + ": has no " + mju_type2Str(type) + " named '" + name +
                     "'");
  }
  return id;
}

int totalWarnings(const mjData* d) {
  int n = 0;
  for (int i = 0; i < mjNWARNING; ++i) n += d->warning[i].number;
  return n;
}

double yawOf(const mjtNum* xmat) { return std::atan2(xmat[3], xmat[0]); }

}  // namespace

std::string defaultModelPath() { return std::string(ASC_FISH_SOURCE_DIR) + "/models/fish.xml"; }

FishSim::FishSim(const std::string& model_path, const Options& options)
    : FishSim(
          [&model_path] {
            if (!std::filesystem::is_regular_file(model_path)) {
              throw ModelError("fish model file not found: '" + model_path + "'");
            }
            char error[1024] = "";
            mjModel* m = mj_loadXML(model_path.c_str(), nullptr, error, sizeof(error));
            if (!m) {
              throw ModelError("cannot load fish model '" + model_path + "': " + error);
            }
            return MjModelPtr(m);
          }(),
          options, "'" + model_path + "'") {}

FishSim FishSim::fromXmlString(const std::string& xml, const Options& options) {
  // MuJoCo 2.2 parses XML from files or its virtual file system only.
  // mjVFS holds megabytes of file names: keep it off the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const std::string name = "fish_from_string.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(xml.size())) != 0) {
    mj_deleteVFS(vfs.get());
    throw ModelError("cannot create an in-memory file for the fish model");
  }
  const int index = mj_findFileVFS(vfs.get(), name.c_str());
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[index]));
  char error[1024] = "";
  mjModel* m = mj_loadXML(name.c_str(), vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!m) throw ModelError(std::string("cannot load fish model from string: ") + error);
  return FishSim(MjModelPtr(m), options, "(from string)");
}

FishSim::FishSim(MjModelPtr model, const Options& options, const std::string& origin)
    : model_(std::move(model)), data_(mj_makeData(model_.get())) {
  if (!data_) throw ModelError("fish model " + origin + ": mj_makeData failed");
  if (!(options.control_period > 0.0) || !std::isfinite(options.control_period)) {
    std::ostringstream msg;
    msg << "control_period must be a positive number of seconds, got " << options.control_period;
    throw std::invalid_argument(msg.str());
  }
  const double dt = model_->opt.timestep;
  const double ratio = options.control_period / dt;
  substeps_ = static_cast<int>(std::lround(ratio));
  if (substeps_ < 1 || std::abs(ratio - substeps_) > 1e-6 * ratio) {
    std::ostringstream msg;
    msg << "control_period " << options.control_period << " s is not a whole multiple of the model's timestep "
        << dt << " s";
    throw std::invalid_argument(msg.str());
  }
  for (int i = 0; i < kNumJoints; ++i) {
    const double o = options.servo_zero_offsets[i];
    if (!(std::abs(o) <= kJointLimit)) {
      std::ostringstream msg;
      msg << "servo_zero_offsets[" << i << "] (" << jointNames()[i] << ") = " << o
          << " rad must be finite and within +-" << kJointLimit << " rad";
      throw std::invalid_argument(msg.str());
    }
  }
  if (options.walls) options.walls->validate("walls");
  options_ = options;
  control_period_ = options.control_period;
  lookUpIndices(origin);
  reset();
}

FishSim::FishSim(const FishSim& other)
    : model_(mj_copyModel(nullptr, other.model_.get())),
      data_(mj_copyData(nullptr, model_.get(), other.data_.get())),
      options_(other.options_),
      control_period_(other.control_period_),
      substeps_(other.substeps_),
      wall_contacts_(other.wall_contacts_),
      energy_(other.energy_),
      qpos_x_(other.qpos_x_),
      qpos_y_(other.qpos_y_),
      qpos_yaw_(other.qpos_yaw_),
      qvel_x_(other.qvel_x_),
      qvel_y_(other.qvel_y_),
      qvel_yaw_(other.qvel_yaw_),
      joint_qpos_(other.joint_qpos_),
      joint_qvel_(other.joint_qvel_),
      actuator_(other.actuator_),
      body_(other.body_) {}

void FishSim::lookUpIndices(const std::string& origin) {
  const mjModel* m = model_.get();
  const char* root[3] = {"root_x", "root_y", "root_yaw"};
  int qpos[3], qvel[3];
  for (int i = 0; i < 3; ++i) {
    const int j = requireId(m, mjOBJ_JOINT, root[i], origin);
    qpos[i] = m->jnt_qposadr[j];
    qvel[i] = m->jnt_dofadr[j];
  }
  qpos_x_ = qpos[0], qpos_y_ = qpos[1], qpos_yaw_ = qpos[2];
  qvel_x_ = qvel[0], qvel_y_ = qvel[1], qvel_yaw_ = qvel[2];
  for (int i = 0; i < kNumJoints; ++i) {
    const int j = requireId(m, mjOBJ_JOINT, jointNames()[i].c_str(), origin);
    joint_qpos_[i] = m->jnt_qposadr[j];
    joint_qvel_[i] = m->jnt_dofadr[j];
    actuator_[i] = requireId(m, mjOBJ_ACTUATOR, kActuatorNames[i], origin);
    if (m->actuator_trntype[actuator_[i]] != mjTRN_JOINT || m->actuator_trnid[2 * actuator_[i]] != j) {
      throw ModelError("fish model " + origin + ": actuator '" + kActuatorNames[i] + "' does not drive '" +
                       jointNames()[i] + "'");
    }
  }
  for (int i = 0; i <= kNumJoints; ++i) body_[i] = requireId(m, mjOBJ_BODY, kBodyNames[i], origin);
}

void FishSim::reset(const Pose2D& start) {
  mj_resetData(model_.get(), data_.get());
  data_->qpos[qpos_x_] = start.x;
  data_->qpos[qpos_y_] = start.y;
  data_->qpos[qpos_yaw_] = start.yaw;
  energy_ = 0.0;
  mj_forward(model_.get(), data_.get());
}

std::shared_ptr<const mjData> FishSim::snapshot() const {
  mjData* copy = mj_copyData(nullptr, model_.get(), data_.get());
  if (!copy) throw ModelError("FishSim::snapshot: cannot copy the simulator state");
  return std::shared_ptr<const mjData>(copy, [](const mjData* d) { mj_deleteData(const_cast<mjData*>(d)); });
}

void FishSim::restore(const mjData& snapshot) {
  const mjModel* m = model_.get();
  if (snapshot.nbuffer != data_->nbuffer || snapshot.nstack != data_->nstack) {
    throw ModelError("FishSim::restore: the snapshot is of another model");
  }
  mj_copyData(data_.get(), m, &snapshot);
  data_->time = 0.0;
  energy_ = 0.0;
}

StepStatus FishSim::step(const JointVector& command) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  for (int i = 0; i < kNumJoints; ++i) {
    if (!std::isfinite(command[i])) {
      return {false, "servo command for " + jointNames()[i] + " is not finite"};
    }
    const int a = actuator_[i];
    d->ctrl[a] = std::clamp(command[i] + options_.servo_zero_offsets[i], m->actuator_ctrlrange[2 * a],
                            m->actuator_ctrlrange[2 * a + 1]);
  }
  const int warnings_before = totalWarnings(d);
  const double dt = m->opt.timestep;
  for (int s = 0; s < substeps_; ++s) {
    mj_step(m, d);
    keepInTank();
    // Servo power after the step, held over the step (rectangle rule on the step's end state).
    double power = 0.0;
    for (int i = 0; i < kNumJoints; ++i) {
      power += std::abs(d->actuator_force[actuator_[i]] * d->qvel[joint_qvel_[i]]);
    }
    energy_ += power * dt;
  }
  if (totalWarnings(d) != warnings_before) {
    for (int i = 0; i < mjNWARNING; ++i) {
      if (d->warning[i].number > 0) {
        return {false, std::string("MuJoCo warning: ") + mju_warningText(i, d->warning[i].lastinfo)};
      }
    }
  }
  for (int i = 0; i < m->nq; ++i) {
    if (!std::isfinite(d->qpos[i])) return {false, "simulation state is not finite"};
  }
  for (int i = 0; i < m->nv; ++i) {
    if (!std::isfinite(d->qvel[i])) return {false, "simulation velocity is not finite"};
  }
  return {};
}

bool FishSim::keepInTank() {
  if (!options_.walls) return false;
  const TankWalls& w = *options_.walls;
  mjData* d = data_.get();
  bool moved = false;
  // One axis at a time: a corner stops both components.
  const auto clampAxis = [&](int qpos, int qvel, double lo, double hi) {
    if (d->qpos[qpos] < lo) {
      d->qpos[qpos] = lo;
      d->qvel[qvel] = std::max(d->qvel[qvel], 0.0);
      moved = true;
    } else if (d->qpos[qpos] > hi) {
      d->qpos[qpos] = hi;
      d->qvel[qvel] = std::min(d->qvel[qvel], 0.0);
      moved = true;
    }
  };
  clampAxis(qpos_x_, qvel_x_, w.x_min, w.x_max);
  clampAxis(qpos_y_, qvel_y_, w.y_min, w.y_max);
  if (moved) ++wall_contacts_;
  return moved;
}

FishState FishSim::observe() const {
  const mjData* d = data_.get();
  FishState s;
  s.time = d->time;
  s.pose.x = d->qpos[qpos_x_];
  s.pose.y = d->qpos[qpos_y_];
  s.pose.yaw = d->qpos[qpos_yaw_];
  s.vx_world = d->qvel[qvel_x_];
  s.vy_world = d->qvel[qvel_y_];
  s.yaw_rate = d->qvel[qvel_yaw_];
  const double c = std::cos(s.pose.yaw), sn = std::sin(s.pose.yaw);
  s.v_forward = c * s.vx_world + sn * s.vy_world;
  s.v_lateral = -sn * s.vx_world + c * s.vy_world;
  for (int i = 0; i < kNumJoints; ++i) {
    s.q[i] = d->qpos[joint_qpos_[i]];
    s.dq[i] = d->qvel[joint_qvel_[i]];
    s.tau[i] = d->actuator_force[actuator_[i]];
  }
  s.energy = energy_;
  return s;
}

std::array<Pose2D, kNumJoints + 1> FishSim::linkPoses() const {
  std::array<Pose2D, kNumJoints + 1> poses;
  for (int i = 0; i <= kNumJoints; ++i) {
    const int b = body_[i];
    poses[i].x = data_->xpos[3 * b];
    poses[i].y = data_->xpos[3 * b + 1];
    poses[i].yaw = yawOf(data_->xmat + 9 * b);
  }
  return poses;
}

}  // namespace asc_fish
