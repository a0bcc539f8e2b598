#pragma once
// WorldParams: the physical properties of the fish and its water that differ between the model and a
// real fish (system identification fits them) or between randomised training worlds (the randomiser draws
// them). One struct, one validation, one function that writes them into an mjModel, so a fitted
// model and a randomised world are made by the same code.
//
// Geom classes: the caudal fin ("fin_geom") is the "fin" class; every other geom that takes part in
// the fluid model (head, links 1-3, peduncle) is the "body" class. Each class has MuJoCo 2.2's five
// `fluidcoef` values (blunt drag, slender drag, angular drag, Kutta lift, Magnus lift).
#include <array>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "asc_fish/core/sim/fish_types.h"

namespace asc_fish {

constexpr int kNumFluidCoefficients = 5;
using FluidCoefficients = std::array<double, kNumFluidCoefficients>;

// "blunt_drag", "slender_drag", "angular_drag", "kutta_lift", "magnus_lift" (MuJoCo's order).
const std::array<std::string, kNumFluidCoefficients>& fluidCoefficientNames();

// Bounds of WorldParams::servo_zero (rad) and servo_gain: beyond them the servo is broken, not off.
constexpr double kMaxServoZero = 0.3;
constexpr double kMinServoGain = 0.5;
constexpr double kMaxServoGain = 1.5;

struct WorldParams {
  FluidCoefficients body_fluid{0.3, 0.0, 0.5, 3.0, 0.0};
  FluidCoefficients fin_fluid{1.0, 0.25, 0.5, 1.0, 0.0};
  double kp = 4.0;              // position-servo gain of all four servos (N m / rad)
  // Servo calibration, joint1..joint4: servo i drives its joint towards
  //   servo_gain[i] * command[i] + servo_zero[i]   (rad)
  // with stiffness kp. A servo mounted or calibrated a little off (zero), or whose horn turns more or
  // less than commanded (gain). The command is clamped to the actuator's ctrlrange before the gain
  // and zero act (the board limits what it is sent, not where the servo ends up); a target past the
  // joint's range is held by the joint limit. Keys zero_joint1..4 (|zero| <= kMaxServoZero) and
  // gain_joint1..4 (within [kMinServoGain, kMaxServoGain]).
  std::array<double, kNumJoints> servo_zero{0.0, 0.0, 0.0, 0.0};
  std::array<double, kNumJoints> servo_gain{1.0, 1.0, 1.0, 1.0};
  double mass_scale = 1.0;      // multiplies every link's mass (relative to the base model)
  double inertia_scale = 1.0;   // multiplies every link's inertia (relative to the base model)
  std::array<double, 3> wind{0.0, 0.0, 0.0};  // velocity of the water (m/s), MuJoCo's opt.wind
  // Control ticks between a command being sent and the servo acting on it. Not a model property:
  // whoever steps the sim applies it (replay does; FishSim does not).
  int command_delay_ticks = 0;

  // Throws std::invalid_argument naming the key ("fin.kutta_lift", "kp", ...) and the bad value.
  void validate() const;
};

// Keys of the real-valued parameters, in a fixed order: "body.blunt_drag" .. "fin.magnus_lift",
// "kp", "mass_scale", "inertia_scale", "wind_x", "wind_y", "wind_z", "zero_joint1" .. "zero_joint4",
// "gain_joint1" .. "gain_joint4".
const std::vector<std::string>& worldParamKeys();
// Access by key; throws std::invalid_argument naming an unknown key and listing the known ones.
double worldParam(const WorldParams& p, const std::string& key);
void setWorldParam(WorldParams* p, const std::string& key, double value);

// base with the values of `keys` set (the keys of worldParamKeys()) and command_delay_ticks, validated:
// what a simulator's set_world request (srv/SetWorld.srv) means. Throws std::invalid_argument naming
// an unknown or repeated key, a non-finite or out-of-range value, or keys and values of different
// lengths.
WorldParams worldParamsWith(const WorldParams& base, const std::vector<std::string>& keys,
                            const std::vector<double>& values, int command_delay_ticks);

// The parameters a model has: fluid coefficients of its geom classes, K_p of its servos (-biasprm[1]),
// each servo's gain (gainprm[0] / K_p) and zero (biasprm[0] / K_p), its wind; scales 1, delay 0.
// Throws ModelError when the geoms of one class, or the servos' K_p, disagree, or a servo does not
// drive one of joint1..joint4 (then the model is not one WorldParams can describe).
WorldParams worldParamsOf(const mjModel& m);

// Writes p into target. Masses and inertias are base's times the scales (so applying twice does not
// compound); everything else is absolute. Servo i (the actuator on joint i) becomes MuJoCo's affine
// position servo force = kp * gain_i * ctrl + kp * zero_i - kp * q. base and target must be the same model structure (target
// usually a copy of base). Validates p first.
void applyWorldParams(const WorldParams& p, const mjModel& base, mjModel* target);

// Copies back from base every model field applyWorldParams writes, so target has exactly base's
// values again (not a re-derived -K_p or mass * 1.0). Same structure as applyWorldParams.
void restoreWorldParams(const mjModel& base, mjModel* target);

// Loads the MJCF at source_path, applies p and saves it as MJCF to out_path, with `comment` (may be
// empty) as an XML comment at the top. MuJoCo 2.2 does not copy fluid coefficients back when it
// saves, so they are written into the saved text here. Uses MuJoCo's global "last loaded model":
// call it from one thread while no other thread loads a model. Throws ModelError naming the file.
void writeModelXml(const std::string& source_path, const WorldParams& p, const std::string& out_path,
                   const std::string& comment = "");

}  // namespace asc_fish
