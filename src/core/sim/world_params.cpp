#include "asc_fish/core/sim/world_params.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/util/to_text.h"

namespace asc_fish {
namespace {

constexpr const char* kFinGeom = "fin_geom";
constexpr double kMaxDelayTicks = 50;  // a second at 50 Hz: beyond it the "fish" is not being driven

enum class GeomClass { kNone, kBody, kFin };

GeomClass geomClass(const mjModel& m, int g) {
  // geom_fluid[0] is the interaction switch: 0 for geoms without fluidshape="ellipsoid".
  if (m.geom_fluid[mjNFLUID * g] <= 0.0) return GeomClass::kNone;
  const char* name = mj_id2name(&m, mjOBJ_GEOM, g);
  if (name && std::string(name) == kFinGeom) return GeomClass::kFin;
  return GeomClass::kBody;
}

void requireFinite(const std::string& key, double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("world parameter " + key + " must be finite, got " + toText(v, 10));
}

void requirePositive(const std::string& key, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument("world parameter " + key + " must be a positive number, got " + toText(v, 10));
  }
}

// Which of joint1..joint4 actuator a drives; throws ModelError for any other actuator (WorldParams
// has one zero and gain per fish servo).
int servoOf(const mjModel& m, int a) {
  const char* joint = m.actuator_trntype[a] == mjTRN_JOINT ? mj_id2name(&m, mjOBJ_JOINT, m.actuator_trnid[2 * a]) : nullptr;
  for (int i = 0; joint && i < kNumJoints; ++i) {
    if (jointNames()[i] == joint) return i;
  }
  const char* name = mj_id2name(&m, mjOBJ_ACTUATOR, a);
  throw ModelError(std::string("actuator '") + (name ? name : "?") +
                   "' does not drive one of joint1..joint4: WorldParams describes the fish's four servos");
}

std::string joined(const FluidCoefficients& c) {
  std::string out;
  for (int i = 0; i < kNumFluidCoefficients; ++i) out += (i ? " " : "") + toText(c[i], 10);
  return out;
}

}  // namespace

const std::array<std::string, kNumFluidCoefficients>& fluidCoefficientNames() {
  static const std::array<std::string, kNumFluidCoefficients> names{"blunt_drag", "slender_drag", "angular_drag",
                                                                    "kutta_lift", "magnus_lift"};
  return names;
}

void WorldParams::validate() const {
  for (int i = 0; i < kNumFluidCoefficients; ++i) {
    for (const auto& [cls, c] : {std::pair<const char*, const FluidCoefficients*>{"body", &body_fluid},
                                 std::pair<const char*, const FluidCoefficients*>{"fin", &fin_fluid}}) {
      const std::string key = std::string(cls) + "." + fluidCoefficientNames()[i];
      requireFinite(key, (*c)[i]);
      // Negative drag pumps energy into the water's motion: the simulation blows up.
      if ((*c)[i] < 0.0) throw std::invalid_argument("world parameter " + key + " must be >= 0, got " + toText((*c)[i], 10));
    }
  }
  requirePositive("kp", kp);
  requirePositive("mass_scale", mass_scale);
  requirePositive("inertia_scale", inertia_scale);
  requireFinite("wind_x", wind[0]);
  requireFinite("wind_y", wind[1]);
  requireFinite("wind_z", wind[2]);
  for (int i = 0; i < kNumJoints; ++i) {
    const std::string zero = "zero_" + jointNames()[i], gain = "gain_" + jointNames()[i];
    if (!(std::abs(servo_zero[i]) <= kMaxServoZero)) {
      throw std::invalid_argument("world parameter " + zero + " must be within +-" + toText(kMaxServoZero, 10) +
                                  " rad, got " + toText(servo_zero[i], 10));
    }
    if (!(servo_gain[i] >= kMinServoGain && servo_gain[i] <= kMaxServoGain)) {
      throw std::invalid_argument("world parameter " + gain + " must be within [" + toText(kMinServoGain, 10) + ", " +
                                  toText(kMaxServoGain, 10) + "], got " + toText(servo_gain[i], 10));
    }
  }
  if (command_delay_ticks < 0 || command_delay_ticks > kMaxDelayTicks) {
    throw std::invalid_argument("world parameter command_delay_ticks must be in [0, " + toText(kMaxDelayTicks, 10) +
                                "], got " + std::to_string(command_delay_ticks));
  }
}

const std::vector<std::string>& worldParamKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const char* cls : {"body", "fin"}) {
      for (const auto& n : fluidCoefficientNames()) k.push_back(std::string(cls) + "." + n);
    }
    for (const char* s : {"kp", "mass_scale", "inertia_scale", "wind_x", "wind_y", "wind_z"}) k.push_back(s);
    for (const auto& j : jointNames()) k.push_back("zero_" + j);
    for (const auto& j : jointNames()) k.push_back("gain_" + j);
    return k;
  }();
  return keys;
}

namespace {
double* slotOf(WorldParams* p, const std::string& key) {
  for (int i = 0; i < kNumFluidCoefficients; ++i) {
    if (key == "body." + fluidCoefficientNames()[i]) return &p->body_fluid[i];
    if (key == "fin." + fluidCoefficientNames()[i]) return &p->fin_fluid[i];
  }
  if (key == "kp") return &p->kp;
  if (key == "mass_scale") return &p->mass_scale;
  if (key == "inertia_scale") return &p->inertia_scale;
  if (key == "wind_x") return &p->wind[0];
  if (key == "wind_y") return &p->wind[1];
  if (key == "wind_z") return &p->wind[2];
  for (int i = 0; i < kNumJoints; ++i) {
    if (key == "zero_" + jointNames()[i]) return &p->servo_zero[i];
    if (key == "gain_" + jointNames()[i]) return &p->servo_gain[i];
  }
  std::string known;
  for (const auto& k : worldParamKeys()) known += (known.empty() ? "" : ", ") + k;
  throw std::invalid_argument("unknown world parameter '" + key + "' (known: " + known + ")");
}
}  // namespace

double worldParam(const WorldParams& p, const std::string& key) {
  WorldParams copy = p;
  return *slotOf(&copy, key);
}

void setWorldParam(WorldParams* p, const std::string& key, double value) { *slotOf(p, key) = value; }

WorldParams worldParamsOf(const mjModel& m) {
  WorldParams p;
  bool seen[2] = {false, false};
  for (int g = 0; g < m.ngeom; ++g) {
    const GeomClass cls = geomClass(m, g);
    if (cls == GeomClass::kNone) continue;
    FluidCoefficients c;
    for (int i = 0; i < kNumFluidCoefficients; ++i) c[i] = m.geom_fluid[mjNFLUID * g + 1 + i];
    const int k = cls == GeomClass::kFin ? 1 : 0;
    FluidCoefficients& slot = k ? p.fin_fluid : p.body_fluid;
    if (seen[k] && slot != c) {
      const char* name = mj_id2name(&m, mjOBJ_GEOM, g);
      throw ModelError(std::string("geom '") + (name ? name : "?") + "' has fluidcoef \"" + joined(c) +
                       "\" but another " + (k ? "fin" : "body") + " geom has \"" + joined(slot) +
                       "\": one value per geom class is expected");
    }
    slot = c;
    seen[k] = true;
  }
  if (!seen[0] || !seen[1]) throw ModelError("the model has no fluid geom of class " + std::string(seen[0] ? "fin (fin_geom)" : "body"));
  if (m.nu < 1) throw ModelError("the model has no actuators: K_p is undefined");
  // The stiffness is the bias on the angle; the gain on ctrl is K_p times the servo's gain.
  p.kp = -m.actuator_biasprm[1];
  for (int a = 0; a < m.nu; ++a) {
    const double kp = -m.actuator_biasprm[mjNBIAS * a + 1];
    if (kp != p.kp) {
      throw ModelError("the servos have different K_p (" + toText(p.kp, 10) + " and " + toText(kp, 10) +
                       "): one value is expected");
    }
    if (!(kp > 0.0)) throw ModelError("servo " + std::to_string(a) + " is not a position servo (biasprm[1] = " + toText(-kp, 10) + ")");
    const int i = servoOf(m, a);
    p.servo_gain[i] = m.actuator_gainprm[mjNGAIN * a] / kp;
    p.servo_zero[i] = m.actuator_biasprm[mjNBIAS * a] / kp;
  }
  for (int i = 0; i < 3; ++i) p.wind[i] = m.opt.wind[i];
  return p;
}

void applyWorldParams(const WorldParams& p, const mjModel& base, mjModel* target) {
  p.validate();
  if (base.ngeom != target->ngeom || base.nbody != target->nbody || base.nu != target->nu) {
    throw ModelError("applyWorldParams: base and target are different models");
  }
  for (int g = 0; g < target->ngeom; ++g) {
    const GeomClass cls = geomClass(*target, g);
    if (cls == GeomClass::kNone) continue;
    const FluidCoefficients& c = cls == GeomClass::kFin ? p.fin_fluid : p.body_fluid;
    for (int i = 0; i < kNumFluidCoefficients; ++i) target->geom_fluid[mjNFLUID * g + 1 + i] = c[i];
  }
  for (int a = 0; a < target->nu; ++a) {
    // A position servo is gain K_p on ctrl and bias -K_p on the joint angle; a calibrated-off servo
    // is K_p * (gain * ctrl + zero - q): MuJoCo's affine bias carries the zero.
    const int i = servoOf(*target, a);
    target->actuator_gainprm[mjNGAIN * a] = p.kp * p.servo_gain[i];
    target->actuator_biasprm[mjNBIAS * a] = p.kp * p.servo_zero[i];
    target->actuator_biasprm[mjNBIAS * a + 1] = -p.kp;
  }
  for (int b = 1; b < target->nbody; ++b) {
    target->body_mass[b] = base.body_mass[b] * p.mass_scale;
    for (int i = 0; i < 3; ++i) target->body_inertia[3 * b + i] = base.body_inertia[3 * b + i] * p.inertia_scale;
  }
  for (int i = 0; i < 3; ++i) target->opt.wind[i] = p.wind[i];
  // Quantities MuJoCo derives from masses at compile time (body_subtreemass, dof_invweight0) are
  // only used by its constraint solver and visualisation; the planar fish has no constraints.
}

void writeModelXml(const std::string& source_path, const WorldParams& p, const std::string& out_path,
                   const std::string& comment) {
  p.validate();
  static std::mutex mutex;  // mj_loadXML/mj_saveLastXML share MuJoCo's global model
  std::lock_guard<std::mutex> lock(mutex);
  std::ifstream probe(source_path);
  if (!probe) throw ModelError("fish model file not found: '" + source_path + "'");
  char error[1024] = "";
  MjModelPtr base(mj_loadXML(source_path.c_str(), nullptr, error, sizeof(error)));
  if (!base) throw ModelError("cannot load fish model '" + source_path + "': " + error);
  MjModelPtr model(mj_copyModel(nullptr, base.get()));
  applyWorldParams(p, *base, model.get());
  // Save to memory first: the text still needs the fluid coefficients.
  const std::string tmp = out_path + ".tmp";
  if (!mj_saveLastXML(tmp.c_str(), model.get(), error, sizeof(error))) {
    throw ModelError("cannot write model '" + out_path + "': " + error);
  }
  std::ifstream in(tmp);
  std::stringstream buffer;
  buffer << in.rdbuf();
  in.close();
  std::remove(tmp.c_str());
  std::string text = buffer.str();
  for (int g = 0; g < model->ngeom; ++g) {
    const GeomClass cls = geomClass(*model, g);
    if (cls == GeomClass::kNone) continue;
    const char* name = mj_id2name(model.get(), mjOBJ_GEOM, g);
    if (!name) throw ModelError("cannot write model '" + out_path + "': a fluid geom has no name");
    const std::string value = joined(cls == GeomClass::kFin ? p.fin_fluid : p.body_fluid);
    // Spliced by hand: a replacement string "$1" + "0.3 ..." would read as group 10.
    const std::regex element("<geom name=\"" + std::string(name) + "\"[^>]*>");
    std::smatch m;
    if (std::regex_search(text, m, element)) {
      std::string geom = m.str(0);
      const std::size_t attr = geom.find(" fluidcoef=\"");
      if (attr != std::string::npos) {
        const std::size_t begin = attr + std::string(" fluidcoef=\"").size();
        geom.replace(begin, geom.find('"', begin) - begin, value);
      } else {
        const std::size_t close = geom.rfind(geom.size() >= 2 && geom[geom.size() - 2] == '/' ? "/>" : ">");
        geom.insert(close, " fluidcoef=\"" + value + "\"");
      }
      text.replace(static_cast<std::size_t>(m.position(0)), static_cast<std::size_t>(m.length(0)), geom);
    } else {
      throw ModelError("cannot write model '" + out_path + "': geom '" + name + "' not found in MuJoCo's saved XML");
    }
  }
  std::ofstream out(out_path);
  if (!out) throw ModelError("cannot write model '" + out_path + "'");
  if (!comment.empty()) {
    // "--" may not appear inside an XML comment.
    std::string safe = std::regex_replace(comment, std::regex("--"), "- -");
    out << "<!--\n" << safe << "\n-->\n";
  }
  out << text;
  if (!out) throw ModelError("cannot write model '" + out_path + "'");
}

WorldParams worldParamsWith(const WorldParams& base, const std::vector<std::string>& keys,
                            const std::vector<double>& values, int command_delay_ticks) {
  if (keys.size() != values.size()) {
    throw std::invalid_argument("world: " + std::to_string(keys.size()) + " keys but " +
                                std::to_string(values.size()) + " values");
  }
  WorldParams p = base;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (keys[j] == keys[i]) throw std::invalid_argument("world parameter " + keys[i] + " is given twice");
    }
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument("world parameter " + keys[i] + " must be finite, got " + std::to_string(values[i]));
    }
    setWorldParam(&p, keys[i], values[i]);  // names an unknown key
  }
  p.command_delay_ticks = command_delay_ticks;
  p.validate();
  return p;
}

void restoreWorldParams(const mjModel& base, mjModel* m) {
  std::copy(base.geom_fluid, base.geom_fluid + mjNFLUID * base.ngeom, m->geom_fluid);
  std::copy(base.actuator_gainprm, base.actuator_gainprm + mjNGAIN * base.nu, m->actuator_gainprm);
  std::copy(base.actuator_biasprm, base.actuator_biasprm + mjNBIAS * base.nu, m->actuator_biasprm);
  std::copy(base.body_mass, base.body_mass + base.nbody, m->body_mass);
  std::copy(base.body_inertia, base.body_inertia + 3 * base.nbody, m->body_inertia);
  std::copy(base.opt.wind, base.opt.wind + 3, m->opt.wind);
}

}  // namespace asc_fish
