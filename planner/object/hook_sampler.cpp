#include "planner/object/hook_sampler.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace tangle::planner {

namespace {

const char* kSideNames[4] = {"right", "top", "left", "bottom"};
constexpr double kSiteGridStep = 0.002;        // P1 grid of the site search (m)
constexpr double kSiteAngleStep = M_PI / 180;  // chord directions of the site search
constexpr int kSiteMinHits = 3;                // fewer chord poses than this: no site (noise)

Eigen::Quaterniond uniformRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

}  // namespace

std::array<int, 2> HookSite::linking(int sign) const {
  std::array<int, 2> l{0, 0};
  if (holeSites[0] >= 0) l[holeSites[0]] += sign;
  if (holeSites[1] >= 0) l[holeSites[1]] -= sign;
  return l;
}

HookSampler::HookSampler(std::shared_ptr<const RingWorld> world) : world_(std::move(world)), layout_(*world_) {
  enumerateSites();
}

const HookSite* HookSampler::find(const std::string& name) const {
  for (const HookSite& s : sites_)
    if (s.name == name) return &s;
  return nullptr;
}

int HookSampler::sideLeft(const Eigen::Vector2d& p, const Eigen::Vector2d& u) const {
  double best = 1e18;
  int side = -1;
  for (int axis = 0; axis < 2; ++axis) {
    if (std::abs(u[axis]) < 1e-12) continue;
    const double t = ((u[axis] > 0 ? layout_.hi()[axis] : layout_.lo()[axis]) - p[axis]) / u[axis];
    if (t < best) best = t, side = axis == 0 ? (u[axis] > 0 ? 0 : 2) : (u[axis] > 0 ? 1 : 3);
  }
  return side;
}

void HookSampler::enumerateSites() {
  // Every chord pose with P1 on a grid in a hole and the chord in every direction: those whose
  // crossings are both clear, in different voids, are hooked. Grouped by (hole, side, void of P2)
  // — or by the pair of holes — each group is a site, represented by its most clearance.
  const double rho = layout_.crossingRadius(), radius = layout_.ring().centreRadius;
  std::map<std::tuple<int, int, int>, std::pair<int, HookSite>> found;
  for (int hole = 1; hole < layout_.voidCount(); ++hole) {
    const auto& v = layout_.voidInfo(hole);
    const Eigen::Vector2d lo = v.lo + Eigen::Vector2d::Constant(rho), hi = v.hi - Eigen::Vector2d::Constant(rho);
    if ((hi - lo).minCoeff() < 0) continue;
    const int nx = static_cast<int>((hi.x() - lo.x()) / kSiteGridStep) + 1;
    const int ny = static_cast<int>((hi.y() - lo.y()) / kSiteGridStep) + 1;
    const int na = static_cast<int>(std::round(2 * M_PI / kSiteAngleStep));
    for (int ix = 0; ix < nx; ++ix)
      for (int iy = 0; iy < ny; ++iy)
        for (int ia = 0; ia < na; ++ia) {
          const Eigen::Vector2d p1 = lo + kSiteGridStep * Eigen::Vector2d(ix, iy);
          const double theta = -M_PI + ia * kSiteAngleStep;
          const Eigen::Vector2d d(std::cos(theta), std::sin(theta));
          if (layout_.clearVoid(p1) != hole) continue;
          const int other = layout_.clearVoid(p1 - 2 * radius * d);
          if (other < 0 || other == hole || (other > 0 && other < hole)) continue;  // hole pairs once
          const int side = other > 0 ? -1 : sideLeft(p1, -d);
          const double margin =
              std::min(layout_.materialDistance(p1), layout_.materialDistance(p1 - 2 * radius * d)) - rho;
          auto& [hits, site] = found[{hole, side, other}];
          if (++hits == 1 || margin > site.margin) {
            site.margin = margin;
            site.representative.centre = p1 - radius * d;
            site.representative.theta = theta;
          }
        }
  }
  for (auto& [key, entry] : found) {
    auto& [hits, site] = entry;
    if (hits < kSiteMinHits) continue;
    const auto [hole, side, other] = key;
    site.hole = hole;
    site.other = other;
    site.side = side;
    site.representative.spin = M_PI / 2;
    site.representative.sign = 1;
    site.holeSites = {layout_.voidInfo(hole).holeSite, other > 0 ? layout_.voidInfo(other).holeSite : -1};
    site.name = layout_.voidInfo(hole).name + (other > 0 ? "+" + layout_.voidInfo(other).name : std::string("/") + kSideNames[side]);
    sites_.push_back(site);
  }
  // Hole/outside sites first (by hole, then side), then the hole+hole ones.
  std::stable_sort(sites_.begin(), sites_.end(), [](const HookSite& a, const HookSite& b) {
    return std::tuple(a.other > 0, a.hole, a.side, a.other) < std::tuple(b.other > 0, b.hole, b.side, b.other);
  });
}

std::optional<ChordPose> HookSampler::drawChord(const HookSite& site, std::mt19937_64& rng) const {
  const double rho = layout_.crossingRadius(), radius = layout_.ring().centreRadius;
  const auto& v = layout_.voidInfo(site.hole);
  std::uniform_real_distribution<double> ux(v.lo.x() + rho, v.hi.x() - rho), uy(v.lo.y() + rho, v.hi.y() - rho),
      ua(-M_PI, M_PI);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d p1(ux(rng), uy(rng));
    const double theta = ua(rng);
    const Eigen::Vector2d d(std::cos(theta), std::sin(theta));
    if (layout_.clearVoid(p1) != site.hole || layout_.clearVoid(p1 - 2 * radius * d) != site.other) continue;
    if (site.side >= 0 && sideLeft(p1, -d) != site.side) continue;
    ChordPose c;
    c.centre = p1 - radius * d;
    c.theta = theta;
    return c;
  }
  return std::nullopt;
}

std::optional<sim::Pose> HookSampler::sample(const HookSite& site, int sign, std::mt19937_64& rng,
                                             const HookSampleOptions& o) const {
  std::uniform_real_distribution<double> unit(0, 1), angle(-M_PI, M_PI);
  const auto want = site.linking(sign);
  for (int attempt = 0; attempt < o.attempts; ++attempt) {
    auto c = drawChord(site, rng);
    if (!c) continue;
    c->sign = sign;
    c->spin = o.randomSpin ? angle(rng) : M_PI / 2;
    const double offset = o.maxNormalOffset * (2 * unit(rng) - 1);
    sim::Pose p = liftChord(*c, layout_.ring(), offset);
    const double tiltAxis = angle(rng), tilt = o.maxTilt * unit(rng);
    p.q = (Eigen::Quaterniond(Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(tiltAxis), std::sin(tiltAxis), 0))) * p.q)
              .normalized();
    if (world_->isValid(p) && world_->linking(p) == want) return p;
  }
  return std::nullopt;
}

std::optional<sim::Pose> HookSampler::sampleFree(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                                 std::mt19937_64& rng, int attempts) const {
  for (int attempt = 0; attempt < attempts; ++attempt) {
    sim::Pose p;
    for (int i = 0; i < 3; ++i) p.p[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    p.q = uniformRotation(rng);
    if (world_->isValid(p) && world_->linking(p) == std::array<int, 2>{0, 0}) return p;
  }
  return std::nullopt;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> HookSampler::frontRegion() const {
  const double clear = layout_.halfThickness() + layout_.ring().boundRadius;
  return {Eigen::Vector3d(layout_.lo().x(), 0.5 * (layout_.lo().y() + layout_.hi().y()), -(clear + 0.20)),
          Eigen::Vector3d(layout_.hi().x(), layout_.hi().y() + 0.10, -(clear + 0.01))};
}

std::optional<RingInstance> HookSampler::instance(Problem problem, std::mt19937_64& rng,
                                                  const HookSampleOptions& o) const {
  std::vector<const HookSite*> single, pairs;
  for (const HookSite& s : sites_) (s.other > 0 ? pairs : single).push_back(&s);
  auto pick = [&](const std::vector<const HookSite*>& from) -> const HookSite* {
    if (from.empty()) return nullptr;
    return from[std::uniform_int_distribution<size_t>(0, from.size() - 1)(rng)];
  };
  auto sign = [&] { return std::bernoulli_distribution(0.5)(rng) ? 1 : -1; };
  RingInstance inst;
  inst.problem = problem;
  const HookSite* a = pick(problem == Problem::CenterHook ? pairs : single);
  if (!a) return std::nullopt;
  const HookSite* b = a;
  const int sa = sign();
  int sb = -sa;
  switch (problem) {
    case Problem::TakeOut: b = nullptr; break;
    case Problem::ChangeHole: {
      std::vector<const HookSite*> others;
      for (const HookSite* s : single)
        if (s->holeSites[0] != a->holeSites[0]) others.push_back(s);
      b = pick(others);
      if (!b) return std::nullopt;
      sb = sign();
      break;
    }
    case Problem::FlipReinsert:
    case Problem::CenterHook: break;
  }
  const auto start = sample(*a, sa, rng, o);
  if (!start) return std::nullopt;
  std::optional<sim::Pose> goal;
  if (b) {
    goal = sample(*b, sb, rng, o);
  } else {
    const auto [lo, hi] = frontRegion();
    goal = sampleFree(lo, hi, rng);
  }
  if (!goal) return std::nullopt;
  inst.start = *start;
  inst.goal = *goal;
  inst.startSite = a->name;
  inst.goalSite = b ? b->name : "";
  return inst;
}

}  // namespace tangle::planner
