#include "planner/object/roadmap.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>

#include "sim/error.hpp"

namespace tangle::planner {

double ringTravel(const sim::Pose& a, const sim::Pose& b, double radius) {
  return (a.p - b.p).norm() + radius * sim::angleBetween(a.q, b.q);
}

int UnionFind::add() {
  parent_.push_back(static_cast<int>(parent_.size()));
  rank_.push_back(0);
  ++components_;
  return parent_.back();
}

int UnionFind::find(int v) const {
  while (parent_[v] != v) {
    parent_[v] = parent_[parent_[v]];  // path halving
    v = parent_[v];
  }
  return v;
}

bool UnionFind::unite(int a, int b) {
  a = find(a);
  b = find(b);
  if (a == b) return false;
  if (rank_[a] < rank_[b]) std::swap(a, b);
  parent_[b] = a;
  if (rank_[a] == rank_[b]) ++rank_[a];
  --components_;
  return true;
}

int Roadmap::addVertex(const sim::Pose& pose) {
  vertices_.push_back(pose);
  adjacency_.emplace_back();
  return components_.add();
}

bool Roadmap::hasEdge(int a, int b) const {
  const auto& n = adjacency_[a];
  return std::find(n.begin(), n.end(), b) != n.end();
}

bool Roadmap::addEdge(int a, int b) {
  if (a == b || hasEdge(a, b)) return false;
  edges_.push_back({a, b});
  adjacency_[a].push_back(b);
  adjacency_[b].push_back(a);
  components_.unite(a, b);
  return true;
}

std::vector<int> Roadmap::nearest(const sim::Pose& pose, int count, double radius) const {
  std::vector<std::pair<double, int>> d;
  d.reserve(vertices_.size());
  for (int v = 0; v < vertexCount(); ++v) d.emplace_back(ringTravel(pose, vertices_[v], radius), v);
  const size_t k = std::min<size_t>(static_cast<size_t>(std::max(count, 0)), d.size());
  std::partial_sort(d.begin(), d.begin() + static_cast<long>(k), d.end());
  std::vector<int> out;
  for (size_t i = 0; i < k; ++i) out.push_back(d[i].second);
  return out;
}

std::string Roadmap::contentHash() const {
  std::uint64_t h = 1469598103934665603ull;
  auto byte = [&](unsigned char c) {
    h ^= c;
    h *= 1099511628211ull;
  };
  auto word = [&](std::uint64_t x) {
    for (int i = 0; i < 8; ++i) byte(static_cast<unsigned char>(x >> (8 * i)));
  };
  for (char c : geometry) byte(static_cast<unsigned char>(c));
  word(static_cast<std::uint64_t>(vertices_.size()));
  for (const auto& v : vertices_)
    for (double x : v.toArray7()) {
      std::uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      word(bits);
    }
  word(static_cast<std::uint64_t>(edges_.size()));
  for (const auto& e : edges_) {
    word(static_cast<std::uint64_t>(e.a));
    word(static_cast<std::uint64_t>(e.b));
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

Roadmap Roadmap::subgraph(const std::vector<int>& keep) const {
  Roadmap r;
  r.notes = notes;
  r.geometry = geometry;
  r.validated = validated;
  std::vector<int> index(vertices_.size(), -1);
  for (int v : keep) index[v] = r.addVertex(vertices_[v]);
  for (const auto& e : edges_)
    if (index[e.a] >= 0 && index[e.b] >= 0) r.addEdge(index[e.a], index[e.b]);
  return r;
}

namespace {

constexpr const char* kFormat = "tangle-ring-roadmap";
constexpr int kVersion = 1;

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// A scalar of type T, or InputError naming the field: a wrong-typed value is bad input, never a
// yaml-cpp exception.
template <typename T>
T scalarAs(const std::string& path, const YAML::Node& n, const std::string& field, const char* what) {
  try {
    if (n.IsScalar()) return n.as<T>();
  } catch (const YAML::Exception&) {
  }
  throw InputError(path, field, std::string("must be ") + what);
}

}  // namespace

void Roadmap::save(const std::string& path) const {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw InputError(path, "", "cannot write the file");
    out << "# Ring roadmap for tangle; format in docs/roadmap-format.md.\n"
        << "format: " << kFormat << "\nversion: " << kVersion << "\nframe: card\n"
        << "geometry: \"" << geometry << "\"\n";
    // The hash vouches for the content only when it is what was validated (never re-stamp an
    // edited roadmap just by saving it).
    if (validated && !geometry.empty()) out << "content_hash: \"" << contentHash() << "\"\n";
    out << "notes:" << (notes.empty() ? " []\n" : "\n");
    for (const auto& n : notes) out << "  - " << YAML::Node(n) << "\n";
    out << "vertex_count: " << vertexCount() << "\nedge_count: " << edgeCount() << "\n";
    out << "vertices:" << (vertices_.empty() ? " []\n" : "\n");
    for (const auto& v : vertices_) {
      const auto a = v.toArray7();
      out << "  - [";
      for (int i = 0; i < 7; ++i) out << (i ? ", " : "") << num(a[i]);
      out << "]\n";
    }
    out << "edges:" << (edges_.empty() ? " []\n" : "\n");
    for (const auto& e : edges_) out << "  - [" << e.a << ", " << e.b << "]\n";
    out << "end: true\n";
    if (!out) throw InputError(path, "", "write failed");
  }
  std::filesystem::rename(tmp, path);
}

Roadmap Roadmap::load(const std::string& path) {
  std::error_code ec;  // a name too long to stat is bad input too, not filesystem_error
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "", "no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path, "", "YAML error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  auto need = [&](const char* key) {
    if (!root.IsMap() || !root[key]) throw InputError(path, key, "missing");
    return root[key];
  };
  if (scalarAs<std::string>(path, need("format"), "format", "a string") != kFormat)
    throw InputError(path, "format", "expected '" + std::string(kFormat) + "'");
  if (const int v = scalarAs<int>(path, need("version"), "version", "an integer"); v != kVersion)
    throw InputError(path, "version", "unsupported version " + std::to_string(v) + " (this build reads " +
                                          std::to_string(kVersion) + ")");
  if (scalarAs<std::string>(path, need("frame"), "frame", "a string") != "card")
    throw InputError(path, "frame", "must be 'card'");
  Roadmap r;
  if (root["geometry"]) r.geometry = scalarAs<std::string>(path, root["geometry"], "geometry", "a string");
  if (const YAML::Node ns = root["notes"]) {
    if (!ns.IsSequence()) throw InputError(path, "notes", "must be a list of strings");
    for (size_t i = 0; i < ns.size(); ++i)
      r.notes.push_back(scalarAs<std::string>(path, ns[i], "notes[" + std::to_string(i) + "]", "a string"));
  }
  // The counts are checked right after their list, so a file cut at a line boundary inside the
  // vertex or edge list is reported as such (before the missing `edges` / `end` it also implies).
  auto count = [&](const char* key, int actual) {
    const int expected = scalarAs<int>(path, need(key), key, "an integer");
    if (expected != actual)
      throw InputError(path, key, "says " + std::to_string(expected) + " but the file has " +
                                      std::to_string(actual) + " (truncated or edited?)");
  };

  const YAML::Node vs = need("vertices");
  if (!vs.IsSequence()) throw InputError(path, "vertices", "must be a list");
  std::map<std::array<double, 7>, int> seen;
  for (size_t i = 0; i < vs.size(); ++i) {
    const std::string field = "vertices[" + std::to_string(i) + "]";
    std::vector<double> a;
    try {
      a = vs[i].as<std::vector<double>>();
    } catch (const YAML::Exception&) {
      throw InputError(path, field, "must be a list of 7 numbers");
    }
    const sim::Pose p = sim::parsePose7(a, path, field);
    std::array<double, 7> key{};
    std::copy(a.begin(), a.end(), key.begin());
    if (auto [it, fresh] = seen.emplace(key, static_cast<int>(i)); !fresh)
      throw InputError(path, field, "duplicate of vertices[" + std::to_string(it->second) + "]");
    r.addVertex(p);
  }
  count("vertex_count", r.vertexCount());
  const YAML::Node es = need("edges");
  if (!es.IsSequence()) throw InputError(path, "edges", "must be a list");
  for (size_t i = 0; i < es.size(); ++i) {
    const std::string field = "edges[" + std::to_string(i) + "]";
    std::vector<long> e;
    try {
      e = es[i].as<std::vector<long>>();
    } catch (const YAML::Exception&) {
      throw InputError(path, field, "must be a pair of vertex indices");
    }
    if (e.size() != 2) throw InputError(path, field, "must be a pair of vertex indices");
    for (long v : e)
      if (v < 0 || v >= r.vertexCount())
        throw InputError(path, field, "names vertex " + std::to_string(v) + ", which does not exist");
    if (e[0] == e[1]) throw InputError(path, field, "is a loop");
    if (!r.addEdge(static_cast<int>(e[0]), static_cast<int>(e[1])))
      throw InputError(path, field, "duplicate edge");
  }
  count("edge_count", r.edgeCount());
  if (root["content_hash"]) r.storedHash = scalarAs<std::string>(path, root["content_hash"], "content_hash", "a string");
  r.validated = !r.storedHash.empty() && r.storedHash == r.contentHash();
  if (!root["end"]) throw InputError(path, "end", "missing (the file is truncated?)");
  if (!scalarAs<bool>(path, root["end"], "end", "true")) throw InputError(path, "end", "must be true");
  return r;
}

}  // namespace tangle::planner
