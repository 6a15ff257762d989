#pragma once
// The ring's persistent roadmap: vertices are ring poses in the CARD frame, edges are motions
// that were validated (straight SE(3) interpolation at the planner's resolution). Connected
// components are ours (union-find), rebuilt exactly on load — never taken from OMPL PlannerData.
#include <string>
#include <utility>
#include <vector>

#include "sim/pose.hpp"

namespace tangle::planner {

// Upper bound on how far any point within `radius` of the ring centre moves along the straight
// interpolation from a to b: |dp| + radius * angle. The roadmap's metric and the motion
// validator's step size are both in these units (metres of ring-point travel).
double ringTravel(const sim::Pose& a, const sim::Pose& b, double radius);

class UnionFind {
 public:
  int add();
  int find(int v) const;
  bool unite(int a, int b);  // true if two components merged
  int components() const { return components_; }

 private:
  mutable std::vector<int> parent_;
  std::vector<int> rank_;
  int components_ = 0;
};

class Roadmap {
 public:
  struct Edge {
    int a, b;
  };

  int addVertex(const sim::Pose& cardFramePose);
  // Adds an undirected edge (caller has validated the motion); ignores duplicates and loops.
  bool addEdge(int a, int b);
  bool hasEdge(int a, int b) const;

  int vertexCount() const { return static_cast<int>(vertices_.size()); }
  int edgeCount() const { return static_cast<int>(edges_.size()); }
  const sim::Pose& vertex(int v) const { return vertices_[v]; }
  const std::vector<Edge>& edges() const { return edges_; }
  const std::vector<int>& neighbours(int v) const { return adjacency_[v]; }

  int component(int v) const { return components_.find(v); }
  int componentCount() const { return components_.components(); }

  // The `count` vertices nearest to `pose` by ringTravel (ties by index), nearest first.
  std::vector<int> nearest(const sim::Pose& pose, int count, double radius) const;

  // Documented text format (docs/roadmap-format.md). Load throws InputError(path, field, reason).
  void save(const std::string& path) const;
  static Roadmap load(const std::string& path);

  // Free-form provenance lines kept in the file (how the roadmap was grown).
  std::vector<std::string> notes;
  // The validation key the edges were checked against (RingPlanner::validationKey: the puzzle's
  // geometry fingerprint, clearance and resolution; "" = unknown).
  std::string geometry;
  // True when every vertex and edge is what was validated against `geometry`: built in this
  // process by the planner, or loaded from a file whose content_hash matches its content. A file
  // without the hash, or edited since (a moved vertex, an added edge), loads with false, and a
  // query then re-checks what it uses (docs/roadmap-format.md).
  bool validated = true;
  std::string storedHash;  // the content_hash a loaded file had ("" none)
  // FNV-1a (64 bit, hex) of the validation key, every vertex's seven doubles (bit patterns) and
  // every edge, in order: what `content_hash` stores.
  std::string contentHash() const;
  // Copies the vertices `keep` (in that order) and the edges between them.
  Roadmap subgraph(const std::vector<int>& keep) const;

 private:
  std::vector<sim::Pose> vertices_;
  std::vector<Edge> edges_;
  std::vector<std::vector<int>> adjacency_;
  UnionFind components_;
};

}  // namespace tangle::planner
