// render_episode: shows a saved episode (trajectory.csv) with MuJoCo's own renderer, offscreen
// through OSMesa (no display, no GPU), as PNG frames, a filmstrip and, when ffmpeg is installed, a video.
//
//   render_episode --trajectory final/trajectory.csv --out frames/ [...]   (render_episode --help)
//
// The fish is posed from each row (qpos = x, y, yaw, joint1..4; mj_kinematics, no physics), the
// camera follows the body's middle, the target(s) are drawn as red spheres and the nose's path so
// far as a trail of dots, so the motion reads even on the uniform floor.
#include <GL/osmesa.h>
#include <mujoco/mujoco.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "asc_fish/core/sim/fish_sim.h"
#include "asc_fish/core/sim/fish_types.h"
#include "asc_fish/core/sim/trajectory_io.h"
#include "asc_fish/core/util/tool_args.h"

namespace {

using asc_fish::TrajectorySample;

struct Options {
  std::string trajectory, out, model = asc_fish::defaultModelPath();
  int width = 640, height = 360, strip = 6;
  double fps = 10.0, distance = 1.0;
  std::string view = "top";
  std::vector<std::pair<double, double>> targets;
  bool video = false;
};

const char* kUsage =
    "usage: render_episode --trajectory FILE --out DIR [--model PATH] [--width W] [--height H] [--fps F]\n"
    "                      [--strip N] [--target X,Y]... [--distance M] [--view top|oblique] [--video]\n"
    "Draws a saved episode (trajectory.csv) offscreen: PNG frames, a filmstrip and, with --video and\n"
    "ffmpeg, episode.mp4 in DIR.\n"
    "  --width, --height  frame size in pixels (default 640 x 360); --fps F frames per second (default 10)\n"
    "  --strip N          frames in the filmstrip (default 6; 0: none)\n"
    "  --target X,Y       a target drawn as a red sphere (repeatable)\n"
    "  --distance M       camera distance (default 1.0 m); --view top (default) or oblique\n";

Options parse(int argc, char** argv) {
  Options o;
  long width = o.width, height = o.height, strip = o.strip;
  std::vector<std::string> targets;
  asc_fish::ToolArgs args("render_episode", kUsage);
  args.texts({{"--trajectory", &o.trajectory}, {"--out", &o.out}, {"--model", &o.model}, {"--view", &o.view}});
  args.integers({{"--width", &width, 16, 4096}, {"--height", &height, 16, 4096}, {"--strip", &strip, 0, 50}});
  args.numbers({{"--fps", &o.fps, 0.1, 200}, {"--distance", &o.distance, 0.1, 100}});
  args.lists({{"--target", &targets}});
  args.switches({{"--video", &o.video}});
  args.parse(argc, argv);
  if (o.trajectory.empty()) args.fail("--trajectory is required");
  if (o.out.empty()) args.fail("--out is required");
  if (o.view != "top" && o.view != "oblique") args.fail("--view must be top or oblique, got '" + o.view + "'");
  for (const std::string& v : targets) {
    const std::size_t comma = v.find(',');
    std::pair<double, double> xy;
    if (comma == std::string::npos || !asc_fish::parseDouble(v.substr(0, comma), &xy.first) ||
        !asc_fish::parseDouble(v.substr(comma + 1), &xy.second) || std::abs(xy.first) > 1e4 || std::abs(xy.second) > 1e4)
      args.fail("--target needs X,Y (m, within 1e4), got '" + v + "'");
    o.targets.push_back(xy);
  }
  o.width = static_cast<int>(width);
  o.height = static_cast<int>(height);
  o.strip = static_cast<int>(strip);
  return o;
}

// ---------------------------------------------------------------- PNG (8-bit RGB, zlib)
void chunk(std::ofstream& f, const char* type, const std::vector<unsigned char>& data) {
  auto be32 = [&](uint32_t v) {
    const unsigned char b[4] = {static_cast<unsigned char>(v >> 24), static_cast<unsigned char>(v >> 16),
                                static_cast<unsigned char>(v >> 8), static_cast<unsigned char>(v)};
    f.write(reinterpret_cast<const char*>(b), 4);
  };
  be32(static_cast<uint32_t>(data.size()));
  f.write(type, 4);
  if (!data.empty()) f.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
  uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(type), 4);
  if (!data.empty()) crc = crc32(crc, data.data(), static_cast<uInt>(data.size()));
  be32(static_cast<uint32_t>(crc));
}

// rgb: rows top to bottom.
void writePng(const std::string& path, const std::vector<unsigned char>& rgb, int w, int h) {
  std::vector<unsigned char> raw;
  raw.reserve(static_cast<std::size_t>(h) * (3 * w + 1));
  for (int y = 0; y < h; ++y) {
    raw.push_back(0);  // filter: none
    raw.insert(raw.end(), rgb.begin() + static_cast<long>(y) * 3 * w, rgb.begin() + static_cast<long>(y + 1) * 3 * w);
  }
  uLongf zlen = compressBound(raw.size());
  std::vector<unsigned char> z(zlen);
  if (compress2(z.data(), &zlen, raw.data(), raw.size(), 6) != Z_OK) throw std::runtime_error(path + ": zlib failed");
  z.resize(zlen);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write " + path);
  const unsigned char sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  f.write(reinterpret_cast<const char*>(sig), 8);
  std::vector<unsigned char> ihdr = {static_cast<unsigned char>(w >> 24), static_cast<unsigned char>(w >> 16),
                                     static_cast<unsigned char>(w >> 8), static_cast<unsigned char>(w),
                                     static_cast<unsigned char>(h >> 24), static_cast<unsigned char>(h >> 16),
                                     static_cast<unsigned char>(h >> 8), static_cast<unsigned char>(h),
                                     8, 2, 0, 0, 0};  // 8 bit, RGB, deflate, no filter, no interlace
  chunk(f, "IHDR", ihdr);
  chunk(f, "IDAT", z);
  chunk(f, "IEND", {});
  if (!f) throw std::runtime_error("write failed: " + path);
}

// ---------------------------------------------------------------- offscreen MuJoCo
class OffscreenRenderer {
 public:
  OffscreenRenderer(mjModel* m, int w, int h) : m_(m), w_(w), h_(h), buffer_(static_cast<std::size_t>(w) * h * 4) {
    ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
    if (!ctx_) throw std::runtime_error("OSMesa: cannot create a context");
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, w, h)) {
      OSMesaDestroyContext(ctx_);
      throw std::runtime_error("OSMesa: cannot make the context current");
    }
    // The offscreen framebuffer must hold the image.
    m_->vis.global.offwidth = std::max(m_->vis.global.offwidth, w);
    m_->vis.global.offheight = std::max(m_->vis.global.offheight, h);
    mjv_defaultOption(&opt_);
    mjv_defaultScene(&scn_);
    mjv_makeScene(m_, &scn_, 4000);
    mjr_defaultContext(&con_);
    mjr_makeContext(m_, &con_, mjFONTSCALE_150);
    mjr_setBuffer(mjFB_OFFSCREEN, &con_);
    if (con_.currentBuffer != mjFB_OFFSCREEN) throw std::runtime_error("MuJoCo: no offscreen buffer");
  }
  ~OffscreenRenderer() {
    mjr_freeContext(&con_);
    mjv_freeScene(&scn_);
    OSMesaDestroyContext(ctx_);
  }
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Renders the model's current pose plus extra spheres (x, y, radius, rgba), returns RGB top-down.
  std::vector<unsigned char> render(mjData* d, mjvCamera& cam, const std::vector<std::array<float, 7>>& spheres,
                                    const std::string& label) {
    mjv_updateScene(m_, d, &opt_, nullptr, &cam, mjCAT_ALL, &scn_);
    for (const auto& s : spheres) {
      if (scn_.ngeom >= scn_.maxgeom) break;
      const mjtNum size[3] = {s[2], s[2], s[2]};
      const mjtNum pos[3] = {s[0], s[1], 0.0};
      const float rgba[4] = {s[3], s[4], s[5], s[6]};
      mjv_initGeom(scn_.geoms + scn_.ngeom, mjGEOM_SPHERE, size, pos, nullptr, rgba);
      ++scn_.ngeom;
    }
    const mjrRect viewport = {0, 0, w_, h_};
    mjr_render(viewport, &scn_, &con_);
    if (!label.empty()) mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, label.c_str(), nullptr, &con_);
    std::vector<unsigned char> bottom_up(static_cast<std::size_t>(w_) * h_ * 3);
    mjr_readPixels(bottom_up.data(), nullptr, viewport, &con_);
    std::vector<unsigned char> rgb(bottom_up.size());
    const std::size_t row = static_cast<std::size_t>(w_) * 3;
    for (int y = 0; y < h_; ++y) std::memcpy(&rgb[y * row], &bottom_up[(h_ - 1 - y) * row], row);
    return rgb;
  }

 private:
  mjModel* m_;
  int w_, h_;
  std::vector<unsigned char> buffer_;
  OSMesaContext ctx_ = nullptr;
  mjvOption opt_;
  mjvScene scn_;
  mjrContext con_;
};

int qposOf(const mjModel* m, const char* joint) {
  const int j = mj_name2id(m, mjOBJ_JOINT, joint);
  if (j < 0) throw std::runtime_error(std::string("model has no joint '") + joint + "'");
  return m->jnt_qposadr[j];
}

std::string framePath(const std::string& dir, int n) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%05d.png", n);
  return dir + "/" + name;
}

int run(const Options& o) {
  const auto samples = asc_fish::readTrajectoryCsv(o.trajectory);
  char err[1000] = "";
  std::unique_ptr<mjModel, asc_fish::MjModelDeleter> model(mj_loadXML(o.model.c_str(), nullptr, err, sizeof(err)));
  if (!model) throw std::runtime_error(o.model + ": cannot load model: " + err);
  std::unique_ptr<mjData, asc_fish::MjDataDeleter> data(mj_makeData(model.get()));
  const int adr[7] = {qposOf(model.get(), "root_x"), qposOf(model.get(), "root_y"), qposOf(model.get(), "root_yaw"),
                      qposOf(model.get(), "joint1"), qposOf(model.get(), "joint2"), qposOf(model.get(), "joint3"),
                      qposOf(model.get(), "joint4")};
  const int middle = mj_name2id(model.get(), mjOBJ_BODY, "link2");
  if (middle < 0) throw std::runtime_error(o.model + ": no body 'link2'");
  if (std::system(("mkdir -p '" + o.out + "'").c_str()) != 0) throw std::runtime_error("cannot create " + o.out);

  OffscreenRenderer renderer(model.get(), o.width, o.height);
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FREE;
  cam.distance = o.distance;
  cam.azimuth = 90.0;  // image right = world +x
  cam.elevation = o.view == "top" ? -89.0 : -45.0;

  std::vector<std::array<float, 7>> fixed;
  for (const auto& t : o.targets) fixed.push_back({static_cast<float>(t.first), static_cast<float>(t.second), 0.05f, 0.9f, 0.1f, 0.1f, 1.0f});

  const double t0 = samples.front().t, t1 = samples.back().t;
  auto frameAt = [&](double t) {
    const std::size_t k = asc_fish::sampleIndexAt(samples, t);
    const TrajectorySample& s = samples[k];
    const double q[7] = {s.pose.x, s.pose.y, s.pose.yaw, s.q(0), s.q(1), s.q(2), s.q(3)};
    for (int i = 0; i < 7; ++i) data->qpos[adr[i]] = q[i];
    mj_kinematics(model.get(), data.get());
    for (int i = 0; i < 3; ++i) cam.lookat[i] = data->xpos[3 * middle + i];
    auto spheres = fixed;
    // The nose's path so far: one dot every 0.25 s.
    const std::size_t every = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(0.25 / std::max(1e-6, (t1 - t0) / std::max<std::size_t>(1, samples.size() - 1)))));
    for (std::size_t i = 0; i < k; i += every) {
      spheres.push_back({static_cast<float>(samples[i].pose.x), static_cast<float>(samples[i].pose.y), 0.01f, 1.0f, 1.0f, 1.0f, 0.8f});
    }
    char label[64];
    std::snprintf(label, sizeof(label), "t = %.2f s", s.t);
    return renderer.render(data.get(), cam, spheres, label);
  };

  const int frames = std::max(1, static_cast<int>(std::floor((t1 - t0) * o.fps + 1e-9)) + 1);
  for (int n = 0; n < frames; ++n) writePng(framePath(o.out, n), frameAt(t0 + n / o.fps), o.width, o.height);
  std::cout << "wrote " << frames << " frames " << o.width << "x" << o.height << " to " << o.out << "\n";

  if (o.strip > 0) {
    const int w = o.width * o.strip;
    std::vector<unsigned char> strip(static_cast<std::size_t>(w) * o.height * 3);
    for (int n = 0; n < o.strip; ++n) {
      const double t = o.strip == 1 ? t0 : t0 + (t1 - t0) * n / (o.strip - 1);
      const auto img = frameAt(t);
      for (int y = 0; y < o.height; ++y) {
        std::memcpy(&strip[(static_cast<std::size_t>(y) * w + n * o.width) * 3], &img[static_cast<std::size_t>(y) * o.width * 3],
                    static_cast<std::size_t>(o.width) * 3);
      }
    }
    writePng(o.out + "/filmstrip.png", strip, w, o.height);
    std::cout << "wrote " << o.out << "/filmstrip.png (" << o.strip << " instants, " << w << "x" << o.height << ")\n";
  }

  if (o.video) {
    if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0) {
      std::cerr << "render_episode: ffmpeg is not installed; no video (the frames are written)\n";
      return 0;
    }
    const std::string cmd = "ffmpeg -loglevel error -y -framerate " + std::to_string(o.fps) + " -i '" + o.out +
                            "/frame_%05d.png' -pix_fmt yuv420p -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' '" + o.out +
                            "/episode.mp4'";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("ffmpeg failed: " + cmd);
    std::cout << "wrote " << o.out << "/episode.mp4\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse(argc, argv);  // a usage error exits 2 naming the flag
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::cerr << "render_episode: " << e.what() << "\n";
    return 2;
  }
}
