// `tangle snapshot MODEL.xml OUT.png`: render one state of a model to a PNG — e.g. to see a ring
// pose before placing it in a roadmap.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/commands.hpp"
#include "apps/model_input.hpp"
#include "render/png_writer.hpp"
#include "render/renderer.hpp"
#include "sim/error.hpp"
#include "sim/world.hpp"

namespace tangle::apps {
namespace {

struct SnapshotOptions {
  std::string model;
  std::string out;
  std::string key;
  std::vector<double> qpos;
  std::vector<double> ring;
  std::string camera;
  std::vector<double> lookat;
  std::optional<double> distance, azimuth, elevation;
  std::string size = "640x480";
};

// "WxH" with both integers in [1, kMaxSide]; nullopt if malformed.
constexpr int kMaxSide = 8192;  // well inside OSMesa / llvmpipe framebuffer limits

std::optional<std::pair<int, int>> parseSize(const std::string& s) {
  const auto x = s.find('x');
  if (x == std::string::npos || x == 0 || x + 1 >= s.size()) return std::nullopt;
  auto parsePositive = [](const std::string& t) -> std::optional<int> {
    if (t.empty() || t.size() > 5) return std::nullopt;
    int v = 0;
    for (char c : t) {
      if (c < '0' || c > '9') return std::nullopt;
      v = v * 10 + (c - '0');
    }
    if (v <= 0 || v > kMaxSide) return std::nullopt;
    return v;
  };
  const auto w = parsePositive(s.substr(0, x));
  const auto h = parsePositive(s.substr(x + 1));
  if (!w || !h) return std::nullopt;
  return std::make_pair(*w, *h);
}

void requireFinite(const std::vector<double>& v, const std::string& where, const std::string& flag) {
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw InputError(where, flag, "value " + std::to_string(i + 1) + " is not a finite number");
}

void setRingPose(const mjModel* m, mjData* d, const std::vector<double>& pose,
                 const std::string& where) {
  if (pose.size() != 7)
    throw InputError(where, "--ring",
                     "expected 7 values x,y,z,qw,qx,qy,qz, got " + std::to_string(pose.size()));
  requireFinite(pose, where, "--ring");
  const int body = mj_name2id(m, mjOBJ_BODY, "ring");
  if (body < 0) throw InputError(where, "--ring", "the model has no body 'ring'");
  const int jnt = m->body_jntadr[body];
  if (m->body_jntnum[body] < 1 || m->jnt_type[jnt] != mjJNT_FREE)
    throw InputError(where, "--ring", "body 'ring' has no free joint");
  double q[4] = {pose[3], pose[4], pose[5], pose[6]};
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(norm > 1e-9))
    throw InputError(where, "--ring", "quaternion qw,qx,qy,qz has zero norm");
  double* qpos = d->qpos + m->jnt_qposadr[jnt];
  for (int i = 0; i < 3; ++i) qpos[i] = pose[static_cast<size_t>(i)];
  for (int i = 0; i < 4; ++i) qpos[3 + i] = q[i] / norm;
}

void runSnapshot(const SnapshotOptions& o) {
  const auto size = parseSize(o.size);  // validated by CLI11 already
  if (!size) throw InputError("--size", "", "expected WxH, got '" + o.size + "'");

  // Inputs first, GL last: a context and mjr_makeContext take most of a second of CPU.
  render::requirePngWritable(o.out);
  sim::ModelPtr model = loadModelInput(o.model);  // a URDF is validated with urdfdom first
  const mjModel* m = model.get();
  if (!o.camera.empty()) sim::requireId(m, mjOBJ_CAMERA, o.camera, o.model);
  sim::DataPtr data = sim::makeData(m);
  mjData* d = data.get();

  if (!o.key.empty()) {
    const int key = mj_name2id(m, mjOBJ_KEY, o.key.c_str());
    if (key < 0) throw InputError(o.model, "key '" + o.key + "'", "not found in the model");
    mj_resetDataKeyframe(m, d, key);
  }
  if (!o.qpos.empty()) {
    if (static_cast<int>(o.qpos.size()) != m->nq)
      throw InputError(o.model, "--qpos",
                       "got " + std::to_string(o.qpos.size()) + " values, the model has nq = " +
                           std::to_string(m->nq));
    requireFinite(o.qpos, o.model, "--qpos");
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = o.qpos[static_cast<size_t>(i)];
  }
  if (!o.ring.empty()) setRingPose(m, d, o.ring, o.model);
  mj_forward(m, d);

  render::CameraSpec cam;
  cam.cameraName = o.camera;
  if (!o.lookat.empty()) {
    if (o.lookat.size() != 3)
      throw InputError("--lookat", "", "expected 3 values x,y,z, got " +
                                           std::to_string(o.lookat.size()));
    requireFinite(o.lookat, "--lookat", "");
    cam.lookat = {o.lookat[0], o.lookat[1], o.lookat[2]};
  }
  cam.distance = o.distance;
  cam.azimuth = o.azimuth;
  cam.elevation = o.elevation;
  if (cam.distance && !(*cam.distance > 0 && std::isfinite(*cam.distance)))
    throw InputError("--distance", "", "must be a positive number");

  render::OffscreenRenderer renderer(m, size->first, size->second, o.model);
  const render::Image img = renderer.render(d, cam);
  render::writePng(o.out, img);
  std::printf("wrote %s (%dx%d)\n", o.out.c_str(), img.width, img.height);
}

}  // namespace

void addSnapshotCommand(CLI::App& app) {
  auto o = std::make_shared<SnapshotOptions>();
  CLI::App* sub = app.add_subcommand("snapshot", "Render one state of a model to a PNG");
  sub->add_option("model", o->model, "MJCF (or URDF) model file")->required();
  sub->add_option("out", o->out, "output PNG file")->required();
  sub->add_option("--key", o->key, "start from this keyframe (by name)");
  sub->add_option("--qpos", o->qpos, "joint positions v1,v2,... (exactly nq values)")
      ->delimiter(',');
  sub->add_option("--ring", o->ring, "pose of body 'ring' (free joint): x,y,z,qw,qx,qy,qz")
      ->delimiter(',');
  auto* camera = sub->add_option("--camera", o->camera, "render from this model camera");
  auto* lookat = sub->add_option("--lookat", o->lookat, "free camera target x,y,z")
                     ->delimiter(',');
  auto* distance = sub->add_option("--distance", o->distance, "free camera distance (m)");
  auto* azimuth = sub->add_option("--azimuth", o->azimuth, "free camera azimuth (deg)");
  auto* elevation = sub->add_option("--elevation", o->elevation, "free camera elevation (deg)");
  for (CLI::Option* free : {lookat, distance, azimuth, elevation}) camera->excludes(free);
  sub->add_option("--size", o->size, "image size WxH")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            return parseSize(s) ? std::string()
                                : "expected WxH, each in 1..8192 (e.g. 640x480), got '" +
                                      s + "'";
          },
          "WxH"));
  sub->callback([o] { runSnapshot(*o); });
}

}  // namespace tangle::apps
