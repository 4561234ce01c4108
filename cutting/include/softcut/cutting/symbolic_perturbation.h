#pragma once
// Simulation of Simplicity (Edelsbrunner & Mücke 1990, "Simulation of Simplicity: a technique to
// cope with degenerate cases in geometric algorithms", ACM TOG 9(1)): every point is moved by an
// infinitesimal amount that depends only on who the point is, so that no four points are ever
// coplanar. An orientation that is exactly zero is then decided by the perturbed points, the
// same way in every predicate that uses them, so a blade through a mesh vertex, along an edge or
// within a face is cut as a blade infinitesimally beside it would be: consistently for every tet
// around the vertex, edge or face, and never by rounding luck.
//
// The perturbation. Points are ranked by SymbolicPoint's order; point i's coordinate j (x, y, z =
// 0, 1, 2) moves by eps^(2^(3 rank(i) + j)) for an infinitesimal eps > 0. Mesh nodes rank before
// blade points, so they move by far more: in effect the tissue is moved off the blade, which is
// exact, and the blade's own perturbation decides only what the tissue's leaves undecided (a
// mesh edge in the plane of a planar strip is then crossed by at most one of its triangles).
// Mesh nodes rank by node id; blade points by their coordinates (lexicographic), so a blade
// point that did not move between two poses, or the end pose of one step that is the start pose
// of the next, is the same symbolic point: a paused blade sweeps nothing even symbolically.

#include <Eigen/Core>

#include <cstdint>

namespace softcut::cutting {

class SymbolicPoint {
 public:
  static SymbolicPoint mesh_node(const Eigen::Vector3d& position, std::int64_t node) {
    return SymbolicPoint(position, Kind::mesh_node, node);
  }
  static SymbolicPoint blade_point(const Eigen::Vector3d& position) {
    return SymbolicPoint(position, Kind::blade_point, 0);
  }

  const Eigen::Vector3d& position() const { return position_; }

  // The rank order of the perturbation (earlier = moved farther); equality = the same symbolic
  // point (a mesh node by id, a blade point by exact coordinates).
  friend bool operator<(const SymbolicPoint& a, const SymbolicPoint& b);
  friend bool operator==(const SymbolicPoint& a, const SymbolicPoint& b);

 private:
  enum class Kind : std::uint8_t { mesh_node, blade_point };
  SymbolicPoint(const Eigen::Vector3d& position, Kind kind, std::int64_t node)
      : position_(position), kind_(kind), node_(node) {}

  Eigen::Vector3d position_;
  Kind kind_;
  std::int64_t node_;
};

// The sign of orient3d (exact_predicates.h) of the perturbed points: +1 or -1 whenever the four
// are distinct symbolic points (equal to orient3d's sign when that is not zero), 0 only if two
// of them are the same symbolic point (then no perturbation separates them). Exact for all
// finite inputs whose products neither overflow nor underflow.
int orient3d_symbolic(const SymbolicPoint& a, const SymbolicPoint& b, const SymbolicPoint& c,
                      const SymbolicPoint& d);

}  // namespace softcut::cutting
