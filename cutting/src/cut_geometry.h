#pragma once
// Per-edge and per-face cut geometry of one blade step, shared by the cutters (private to
// cutting/src). Decisions are exact (segment_triangle.h); positions are rounded constructions.

#include <array>
#include <optional>
#include <string>

#include "softcut/cutting/blade.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting::detail {

std::string edge_text(const fem::EdgeKey& edge);
std::string face_text(const fem::FaceKey& face);

// The parameter (from edge.nodes[0]) of the swept surface's single crossing of `edge`, or
// nullopt if it misses. Throws std::runtime_error for a degenerate contact or a second crossing.
std::optional<double> crossing_of(const fem::TetMesh& mesh, const fem::EdgeKey& edge,
                                  const SweptSurface& surface);

// Where the final cutting edge pierces `face`, or nullopt. Throws std::runtime_error for a
// degenerate contact or a second piercing.
std::optional<fem::Vec3> front_point_of(const fem::TetMesh& mesh, const fem::FaceKey& face,
                                        const SweptSurface& surface);

// Barycentric weights of x (in the triangle's plane up to rounding) in the triangle abc.
std::array<double, 3> barycentric(const fem::Vec3& x, const fem::Vec3& a, const fem::Vec3& b,
                                  const fem::Vec3& c);

}  // namespace softcut::cutting::detail
