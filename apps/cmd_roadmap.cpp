// `tangle roadmap init|info|add|grow`: the human-in-the-loop tools of Algorithm 1;
// `tangle roadmap auto OBJECT_MODEL --out FILE [--seed N] [--time S]`: a roadmap from the
// geometry alone (planner/object/auto_roadmap.hpp);
// `tangle roadmap show ROADMAP --out PNG [--model OBJECT_MODEL] [--edges] [--size WxH]`: every
// vertex drawn as a thin ring around the card, coloured by connected component.
// Poses are in the card frame: x,y,z,qw,qx,qy,qz or x,y,z:ROT (e.g. -0.08,0.08,0:y90z180).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <map>

#include <ctime>

#include "apps/commands.hpp"
#include "planner/object/auto_roadmap.hpp"
#include "planner/object/ring_planner.hpp"
#include "planner/scenario.hpp"
#include "render/png_writer.hpp"
#include "render/renderer.hpp"
#include "sim/error.hpp"

namespace tangle::apps {
namespace {

using planner::Roadmap;

struct RoadmapArgs {
  std::string roadmap, model = sim::sourcePath("models/puzzle/ring_card.xml");
  std::string pose, start, goal, out, size = "1280x960";
  double seconds = 10;
  std::uint64_t seed = 1;
  bool verify = false, restamp = false, edges = false;
};

std::shared_ptr<planner::RingWorld> world(const RoadmapArgs& a) {
  return std::make_shared<planner::RingWorld>(sim::loadModel(a.model), a.model);
}

void printSummary(const Roadmap& r) {
  std::map<int, int> sizes;
  for (int v = 0; v < r.vertexCount(); ++v) ++sizes[r.component(v)];
  std::printf("vertices %d, edges %d, components %d", r.vertexCount(), r.edgeCount(), r.componentCount());
  if (sizes.size() > 1) {
    std::printf(" (sizes");
    for (auto [c, n] : sizes) std::printf(" %d", n);
    std::printf(")");
  }
  std::printf("\n");
}

void info(const RoadmapArgs& a) {
  Roadmap r = Roadmap::load(a.roadmap);
  std::printf("%s: ", a.roadmap.c_str());
  printSummary(r);
  if (r.geometry.empty()) std::printf("validation: none (every edge is re-checked when a query uses it)\n");
  else if (!r.validated)
    std::printf("validation: %s: not trusted, edges re-checked when a query uses them\n",
                r.storedHash.empty() ? "no content_hash (an old file, or saved unvalidated)"
                                     : "the content does not match its content_hash (edited by hand?)");
  else std::printf("validation: %s, content hash %s\n", r.geometry.c_str(), r.contentHash().c_str());
  if (a.restamp && !a.verify) throw InputError("command line", "--restamp", "needs --verify (only a verified roadmap is stamped)");
  if (!a.verify) return;
  // Re-check every vertex and edge against the model: catches a roadmap grown on other geometry.
  auto w = world(a);
  const planner::RingPlannerParams params;
  int badV = 0, badE = 0;
  for (int v = 0; v < r.vertexCount(); ++v) badV += !w->isValid(r.vertex(v));
  for (const auto& e : r.edges()) badE += !planner::checkRingMotion(*w, r.vertex(e.a), r.vertex(e.b), params.resolution);
  std::printf("verify on %s: %d invalid vertices, %d invalid edges\n", a.model.c_str(), badV, badE);
  if (badV || badE) throw CLI::RuntimeError(1);
  if (!a.restamp) return;
  // Everything checked on this model: record what it was validated against, with its hash.
  r.geometry = planner::RingPlanner(w, std::make_shared<Roadmap>(), params, 1).validationKey();
  r.validated = true;
  r.save(a.roadmap);
  std::printf("stamped %s: %s, content hash %s\n", a.roadmap.c_str(), r.geometry.c_str(), r.contentHash().c_str());
}

void add(const RoadmapArgs& a) {
  auto roadmap = std::make_shared<Roadmap>(Roadmap::load(a.roadmap));
  planner::RingPlanner p(world(a), roadmap, {}, a.seed);
  const sim::Pose pose = planner::parsePoseSpec(a.pose, "command line", "POSE");
  int linked = 0;
  try {
    const int v = p.addVertex(pose, &linked);
    std::printf("added vertex %d linked to %d neighbours; ", v, linked);
  } catch (const std::invalid_argument& e) {
    throw InputError("command line", "POSE", e.what());
  }
  roadmap->save(a.roadmap);
  printSummary(*roadmap);
}

void grow(const RoadmapArgs& a) {
  auto roadmap = std::make_shared<Roadmap>(Roadmap::load(a.roadmap));
  planner::RingPlanner p(world(a), roadmap, {}, a.seed);
  const sim::Pose s = planner::parsePoseSpec(a.start, "command line", "--start");
  const sim::Pose g = planner::parsePoseSpec(a.goal, "command line", "--goal");
  planner::GrowReport rep;
  try {
    rep = p.grow(s, g, ompl::base::timedPlannerTerminationCondition(a.seconds));
  } catch (const std::invalid_argument& e) {
    throw InputError("command line", "--start/--goal", e.what());
  }
  std::printf("%s (%.3f s, +%d vertices, +%d edges)\n", rep.message.c_str(), rep.seconds, rep.addedVertices,
              rep.addedEdges);
  if (rep.interesting) roadmap->save(a.roadmap);
  printSummary(*roadmap);
}

double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void autoBuild(const RoadmapArgs& a) {
  if (std::filesystem::exists(a.out) && std::filesystem::is_directory(a.out))
    throw InputError(a.out, "", "is a directory (--out names the roadmap file)");
  auto w = world(a);
  planner::AutoRoadmapOptions o;
  o.seed = a.seed;
  Roadmap r;
  const double cpu0 = processCpuSeconds();
  const auto rep = planner::buildAutoRoadmap(w, {}, o, ompl::base::timedPlannerTerminationCondition(a.seconds), r);
  const double cpu = processCpuSeconds() - cpu0;
  std::string sites;
  for (const auto& s : rep.sites) sites += (sites.empty() ? "" : ", ") + s;
  r.notes.push_back("tangle roadmap auto " + a.model + " --seed " + std::to_string(a.seed));
  r.notes.push_back("hook sites: " + sites);
  std::printf("hook sites (%zu): %s\n", rep.sites.size(), sites.c_str());
  std::printf("plane roadmap: %d doors; %d chord poses kept of %d, %d plane edges\n", rep.doors, rep.planeNodes,
              rep.planeSamples, rep.planeEdges);
  std::printf("lifted: %d vertices, %d edges (MuJoCo refused %d vertices, %d edges); %d exits, %d free poses\n",
              rep.liftedVertices, rep.liftedEdges, rep.rejectedVertices, rep.rejectedEdges, rep.exitVertices,
              rep.freeVertices);
  std::printf("GrowRoadmap: %d pairs, %d joined; %d vertices dropped\n", rep.growPairs, rep.growConnected,
              rep.droppedVertices);
  for (const auto& [name, sec] : rep.stages) std::printf("  %-20s %7.2f s\n", name.c_str(), sec);
  std::printf("%s: %s; %.1f s wall, %.1f s CPU; ", a.out.c_str(), rep.message.c_str(), rep.seconds, cpu);
  printSummary(r);
  if (rep.components != 1 || rep.sites.empty()) throw CLI::RuntimeError(1);
  r.save(a.out);
}

// Thin rings (the capsules' axes as lines) for every vertex, coloured by component (largest
// first), and optionally the straight centre path of every edge.
std::vector<mjvGeom> roadmapGeoms(const Roadmap& r, const planner::RingWorld& w, bool edges) {
  static const float palette[][3] = {{0.10f, 0.35f, 0.85f}, {0.85f, 0.15f, 0.10f}, {0.10f, 0.65f, 0.20f},
                                     {0.75f, 0.20f, 0.75f}, {0.95f, 0.55f, 0.05f}, {0.05f, 0.65f, 0.70f},
                                     {0.45f, 0.30f, 0.15f}, {0.40f, 0.40f, 0.40f}};
  std::map<int, int> size;
  for (int v = 0; v < r.vertexCount(); ++v) ++size[r.component(v)];
  std::vector<std::pair<int, int>> order;  // (-size, component)
  for (auto [c, n] : size) order.emplace_back(-n, c);
  std::sort(order.begin(), order.end());
  std::map<int, int> colour;
  for (size_t i = 0; i < order.size(); ++i) colour[order[i].second] = static_cast<int>(std::min<size_t>(i, 7));
  std::vector<mjvGeom> out;
  auto line = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const float* rgb, float alpha, double width) {
    mjvGeom g;
    const float rgba[4] = {rgb[0], rgb[1], rgb[2], alpha};
    mjv_initGeom(&g, mjGEOM_LINE, nullptr, nullptr, nullptr, rgba);
    mjv_makeConnector(&g, mjGEOM_LINE, width, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
    g.category = mjCAT_DECOR;
    out.push_back(g);
  };
  for (int v = 0; v < r.vertexCount(); ++v) {
    const sim::Pose p = w.cardPose() * r.vertex(v);
    for (const auto& axis : w.puzzle().ring.axes)
      line(p * axis[0], p * axis[1], palette[colour[r.component(v)]], 0.6f, 1.5);
  }
  if (edges) {
    const float grey[3] = {0.2f, 0.2f, 0.2f};
    for (const auto& e : r.edges())
      line(w.cardPose() * r.vertex(e.a).p, w.cardPose() * r.vertex(e.b).p, grey, 0.25f, 1.0);
  }
  return out;
}

void show(const RoadmapArgs& a) {
  const Roadmap r = Roadmap::load(a.roadmap);
  int width = 0, height = 0;
  if (std::sscanf(a.size.c_str(), "%dx%d", &width, &height) != 2 || width <= 0 || height <= 0 || width > 8192 ||
      height > 8192)
    throw InputError("command line", "--size", "expected WxH (e.g. 1280x960), got '" + a.size + "'");
  auto w = world(a);
  const mjModel* m = w->model();
  sim::DataPtr d = sim::makeData(m);
  // The model's own ring is moved far out of view; the roadmap's rings are drawn instead.
  sim::Pose away;
  away.p = Eigen::Vector3d(0, 0, -100);
  w->puzzle().setRingPose(std::span<double>(d->qpos, m->nq), away);
  mj_forward(m, d.get());
  render::CameraSpec cam;  // in front of the card (its -z side, where the robot stands), from above left
  const Eigen::Vector3d centre = w->cardPose() * Eigen::Vector3d(0, -0.02, 0);
  const Eigen::Vector3d look = w->cardPose().q * Eigen::Vector3d::UnitZ();
  cam.lookat = {centre.x(), centre.y(), centre.z()};
  cam.distance = 1.1;
  cam.azimuth = std::atan2(look.y(), look.x()) * 180 / M_PI + 30;  // turned a little: rings across the card show as ellipses
  cam.elevation = -20;
  render::OffscreenRenderer renderer(m, width, height, a.model);
  renderer.setExtraGeoms(roadmapGeoms(r, *w, a.edges));
  char text[160];
  std::snprintf(text, sizeof text, "%s: %d vertices, %d edges, %d component%s", a.roadmap.c_str(), r.vertexCount(),
                r.edgeCount(), r.componentCount(), r.componentCount() == 1 ? "" : "s");
  render::writePng(a.out, renderer.render(d.get(), cam, {text}));
  std::printf("wrote %s (%dx%d): %d vertices%s\n", a.out.c_str(), width, height, r.vertexCount(),
              a.edges ? " and their edges" : "");
}

}  // namespace

void addRoadmapCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("roadmap", "grow and inspect the ring's roadmap (Algorithm 1)");
  cmd->require_subcommand(1);
  auto a = std::make_shared<RoadmapArgs>();
  auto common = [&](CLI::App* sub) {
    sub->add_option("roadmap", a->roadmap, "roadmap file (YAML)")->required();
    sub->add_option("--model", a->model, "object-only model (default models/puzzle/ring_card.xml)");
  };
  auto* init = cmd->add_subcommand("init", "write an empty roadmap");
  init->add_option("roadmap", a->roadmap, "roadmap file (YAML)")->required();
  init->callback([a] {
    if (std::filesystem::exists(a->roadmap)) throw InputError(a->roadmap, "", "already exists");
    Roadmap().save(a->roadmap);
    std::printf("wrote empty roadmap %s\n", a->roadmap.c_str());
  });
  auto* inf = cmd->add_subcommand("info", "vertices, edges and connected components");
  common(inf);
  inf->add_flag("--verify", a->verify, "re-check every vertex and edge against the model");
  inf->add_flag("--restamp", a->restamp, "with --verify: if all is valid, store the validation key and content hash");
  inf->callback([a] { info(*a); });
  auto* ad = cmd->add_subcommand("add", "add one pose, linked to its nearest vertices");
  common(ad);
  ad->add_option("pose", a->pose, "pose in the card frame")->required();
  ad->callback([a] { add(*a); });
  auto* gr = cmd->add_subcommand("grow", "one Algorithm-1 step: a start/goal pair");
  common(gr);
  gr->add_option("--start", a->start, "start pose in the card frame")->required();
  gr->add_option("--goal", a->goal, "goal pose in the card frame")->required();
  gr->add_option("--time", a->seconds, "seconds of sampling to connect them")
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            char* end = nullptr;
            const double x = std::strtod(s.c_str(), &end);
            if (s.empty() || *end != '\0' || !std::isfinite(x) || !(x > 0))
              return "must be a positive number of seconds, got '" + s + "'";
            return "";
          },
          "SECONDS"));
  gr->add_option("--seed", a->seed, "random seed");
  gr->callback([a] { grow(*a); });
  auto* au = cmd->add_subcommand("auto", "build a roadmap from the object model's geometry alone");
  au->add_option("model", a->model, "object-only model (card, stand, ring)")->required();
  au->add_option("--out", a->out, "roadmap file to write")->required();
  au->add_option("--seed", a->seed, "random seed");
  au->add_option("--time", a->seconds, "time limit in seconds (default 300)")->check(CLI::PositiveNumber);
  au->preparse_callback([a](std::size_t) { a->seconds = 300; });
  au->callback([a] { autoBuild(*a); });
  auto* sh = cmd->add_subcommand("show", "draw every vertex as a thin ring around the card, coloured by component");
  common(sh);
  sh->add_option("--out", a->out, "PNG file to write")->required();
  sh->add_flag("--edges", a->edges, "also draw each edge's centre path");
  sh->add_option("--size", a->size, "image size WxH (default 1280x960)");
  sh->callback([a] { show(*a); });
}

}  // namespace tangle::apps
