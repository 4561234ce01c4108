#include "softcut/cutting/symbolic_perturbation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "softcut/cutting/exact_predicates.h"
#include "softcut/cutting/segment_triangle.h"

namespace softcut::cutting {
namespace {

// The perturbed determinant expanded independently of the implementation's cofactor scheme: the
// Leibniz sum over the 24 permutations of the 4 x 4 matrix with rows (1, x + e_x, y + e_y, z + e_z),
// each product of entries multiplied out into its monomials in the perturbations (integer
// coordinates, so every coefficient is an exact integer), collected by exponent. The perturbation
// of (point at place k in SymbolicPoint's order, coordinate j) is eps^(2^(3k + j)), so a monomial
// is the bit mask of its perturbations and the smallest mask with a non-zero coefficient dominates.
int sign_by_expansion(const std::array<SymbolicPoint, 4>& points) {
  std::array<int, 4> place{};
  std::array<int, 4> by_order{0, 1, 2, 3};
  std::sort(by_order.begin(), by_order.end(), [&](int i, int j) { return points[i] < points[j]; });
  for (int k = 0; k < 4; ++k) place[static_cast<std::size_t>(by_order[k])] = k;
  std::map<unsigned, long long> coefficient;
  std::array<int, 4> sigma{0, 1, 2, 3};
  do {
    int inversions = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) inversions += sigma[i] > sigma[j];
    const long long sign = inversions % 2 == 0 ? 1 : -1;
    for (unsigned chosen = 0; chosen < 16; ++chosen) {  // rows taking their perturbation
      unsigned mask = 0;
      long long product = sign;
      bool possible = true;
      for (int row = 0; row < 4; ++row) {
        const int column = sigma[static_cast<std::size_t>(row)];
        if (chosen >> row & 1u) {
          if (column == 0) possible = false;  // the ones column is not perturbed
          else mask |= 1u << (3 * place[static_cast<std::size_t>(row)] + column - 1);
        } else {
          product *= column == 0 ? 1LL
                                 : static_cast<long long>(
                                       points[static_cast<std::size_t>(row)].position()(column - 1));
        }
      }
      if (possible) coefficient[mask] += product;
    }
  } while (std::next_permutation(sigma.begin(), sigma.end()));
  for (const auto& [mask, value] : coefficient)
    if (value != 0) return value > 0 ? 1 : -1;
  return 0;
}

Eigen::Vector3d random_lattice_point(std::mt19937& random, int half_width) {
  std::uniform_int_distribution<int> coordinate(-half_width, half_width);
  return {static_cast<double>(coordinate(random)), static_cast<double>(coordinate(random)),
          static_cast<double>(coordinate(random))};
}

// Four points of a small lattice (so that most quadruples are coplanar, collinear or share
// coordinates), each a mesh node of a random id or a blade point.
std::array<SymbolicPoint, 4> random_degenerate_quadruple(std::mt19937& random) {
  std::array<int, 4> ids{};
  std::iota(ids.begin(), ids.end(), 0);
  std::shuffle(ids.begin(), ids.end(), random);
  std::bernoulli_distribution blade(0.4);
  std::array<SymbolicPoint, 4> points{
      SymbolicPoint::blade_point({0, 0, 0}), SymbolicPoint::blade_point({0, 0, 0}),
      SymbolicPoint::blade_point({0, 0, 0}), SymbolicPoint::blade_point({0, 0, 0})};
  for (int k = 0; k < 4; ++k) {
    // Half-width 1: 27 lattice points, so repeated positions and flat quadruples are common.
    const Eigen::Vector3d x = random_lattice_point(random, 1);
    points[static_cast<std::size_t>(k)] =
        blade(random) ? SymbolicPoint::blade_point(x) : SymbolicPoint::mesh_node(x, ids[k]);
  }
  return points;
}

bool distinct(const std::array<SymbolicPoint, 4>& p) {
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      if (p[i] == p[j]) return false;
  return true;
}

int orient(const std::array<SymbolicPoint, 4>& p) {
  return orient3d_symbolic(p[0], p[1], p[2], p[3]);
}

TEST(SymbolicPerturbation, SignEqualsTheExpandedPerturbedDeterminant) {
  std::mt19937 random(11);
  int degenerate = 0, checked = 0;
  for (int sample = 0; sample < 20000; ++sample) {
    const auto points = random_degenerate_quadruple(random);
    if (!distinct(points)) continue;
    ++checked;
    degenerate += orient3d(points[0].position(), points[1].position(), points[2].position(),
                           points[3].position()) == 0;
    ASSERT_EQ(orient(points), sign_by_expansion(points)) << "sample " << sample;
  }
  // The lattice makes exactly flat quadruples common (about a third), so the perturbation's terms
  // are what is tested, not only the unperturbed sign.
  EXPECT_GT(degenerate, checked / 5);
}

TEST(SymbolicPerturbation, NeverZeroForDistinctPointsAndAntisymmetric) {
  std::mt19937 random(12);
  for (int sample = 0; sample < 20000; ++sample) {
    const auto points = random_degenerate_quadruple(random);
    const int sign = orient(points);
    if (!distinct(points)) {
      EXPECT_EQ(sign, 0) << "a repeated symbolic point cannot be perturbed apart";
      continue;
    }
    ASSERT_NE(sign, 0) << "sample " << sample;
    const int exact = orient3d(points[0].position(), points[1].position(), points[2].position(),
                               points[3].position());
    if (exact != 0) {
      EXPECT_EQ(sign, exact) << "sample " << sample;
    }
    // A swap of two points flips the sign; an even permutation keeps it.
    auto swapped = points;
    std::swap(swapped[1], swapped[3]);
    EXPECT_EQ(orient(swapped), -sign) << "sample " << sample;
    const std::array<SymbolicPoint, 4> rotated{points[1], points[2], points[0], points[3]};
    EXPECT_EQ(orient(rotated), sign) << "sample " << sample;
  }
}

// A fan of triangles around a centre, consistently oriented, in a plane with integer coordinates:
// a segment through the centre, or through a spoke, crosses exactly one triangle of the fan
// (never zero, never two), whatever the ids; one that misses the fan's hull crosses none.
TEST(SymbolicPerturbation, ASegmentThroughAFanVertexOrSpokeCrossesExactlyOneTriangle) {
  std::mt19937 random(13);
  const Eigen::Vector3d centre(0, 0, 0);
  const std::array<Eigen::Vector3d, 6> rim{Eigen::Vector3d(2, 0, 0),  Eigen::Vector3d(1, 2, 0),
                                           Eigen::Vector3d(-1, 2, 0), Eigen::Vector3d(-2, 0, 0),
                                           Eigen::Vector3d(-1, -2, 0), Eigen::Vector3d(1, -2, 0)};
  std::vector<std::array<SymbolicPoint, 3>> fan;
  for (std::size_t k = 0; k < rim.size(); ++k)
    fan.push_back({SymbolicPoint::blade_point(centre), SymbolicPoint::blade_point(rim[k]),
                   SymbolicPoint::blade_point(rim[(k + 1) % rim.size()])});
  // Targets on the fan: the centre, points on spokes, and (as a control) ordinary interior points.
  const std::array<Eigen::Vector3d, 5> targets{centre, 0.5 * rim[0], 0.5 * rim[1], 0.25 * rim[4],
                                               Eigen::Vector3d(0.3, 0.2, 0)};
  std::uniform_int_distribution<int> slope(-3, 3);
  for (int sample = 0; sample < 600; ++sample) {
    const Eigen::Vector3d target = targets[static_cast<std::size_t>(sample % targets.size())];
    // A direction with a non-zero z (so the segment pierces the plane), otherwise lattice-valued
    // so that the segment is often in a plane through a spoke.
    const Eigen::Vector3d direction(slope(random), slope(random), 1 + sample % 3);
    const auto p = SymbolicPoint::mesh_node(target - direction, sample);
    const auto q = SymbolicPoint::mesh_node(target + direction, sample + 100000);
    int crossings = 0;
    for (const auto& triangle : fan) crossings += symbolic_crossing(p, q, triangle).has_value();
    EXPECT_EQ(crossings, 1) << "sample " << sample << " through " << target.transpose();
  }
  const auto above = SymbolicPoint::mesh_node({5, 5, 1}, 1), below = SymbolicPoint::mesh_node({5, 5, -1}, 2);
  for (const auto& triangle : fan) EXPECT_FALSE(symbolic_crossing(above, below, triangle));
}

// The mesh is perturbed before the blade, so the tissue, not the blade, leaves the plane: every
// mesh node in the plane of a planar strip moves to the same side of both its triangles. Then an
// edge in the plane is never cut, and of the two edges from an in-plane node straight up and
// straight down exactly one crosses the strip (at kLeastCutParameter from that node).
TEST(SymbolicPerturbation, MeshNodesInThePlaneOfAPlanarStripAllLeaveItToOneSide) {
  const SweptSurface strip =
      sweep(BladePose{{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4, 0, 0)}},
            BladePose{{Eigen::Vector3d(0, 4, 0), Eigen::Vector3d(4, 4, 0)}});
  std::vector<std::array<SymbolicPoint, 3>> triangles;
  for (const auto& t : strip.triangles)
    triangles.push_back({SymbolicPoint::blade_point(t[0]), SymbolicPoint::blade_point(t[1]),
                         SymbolicPoint::blade_point(t[2])});
  ASSERT_EQ(triangles.size(), 2u);
  auto crossings_of = [&](const SymbolicPoint& p, const SymbolicPoint& q, double& parameter) {
    int crossings = 0;
    for (const auto& t : triangles)
      if (const auto crossing = symbolic_crossing(p, q, t)) parameter = *crossing, ++crossings;
    return crossings;
  };
  std::set<int> sides;
  int node = 0;
  for (int x = 0; x <= 4; ++x)
    for (int y = 0; y <= 4; ++y) {
      const auto p = SymbolicPoint::mesh_node(Eigen::Vector3d(x, y, 0), node++);
      for (const auto& t : triangles) sides.insert(orient3d_symbolic(t[0], t[1], t[2], p));
      double parameter = -1;
      // In-plane neighbours (along the strip's diagonal too).
      for (const Eigen::Vector3d& step : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                         Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(1, -1, 0)}) {
        const auto q = SymbolicPoint::mesh_node(p.position() + step, 1000 + node);
        EXPECT_EQ(crossings_of(p, q, parameter), 0) << x << " " << y;
      }
      // Straight up and down from a node inside the strip (not on its boundary).
      if (x == 0 || x == 4 || y == 0 || y == 4) continue;
      const auto up = SymbolicPoint::mesh_node(Eigen::Vector3d(x, y, 1), 2000 + node);
      const auto down = SymbolicPoint::mesh_node(Eigen::Vector3d(x, y, -1), 3000 + node);
      EXPECT_EQ(crossings_of(p, up, parameter) + crossings_of(p, down, parameter), 1) << x << " " << y;
      EXPECT_EQ(parameter, kLeastCutParameter) << "the cut point sits next to the node";
    }
  EXPECT_EQ(sides.size(), 1u) << "in-plane nodes moved to both sides";
}

// A blade that does not move sweeps nothing, even symbolically: its points are the same symbolic
// points in both poses, so each strip triangle has a repeated corner.
TEST(SymbolicPerturbation, APausedBladeSweepsNothing) {
  const BladePose pose{{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)}};
  const SweptSurface strip = sweep(pose, pose);
  for (const auto& t : strip.triangles) {
    // An edge through the blade's own line, exactly.
    const auto crossing = symbolic_crossing(
        SymbolicPoint::mesh_node({0.5, 0, -1}, 0), SymbolicPoint::mesh_node({0.5, 0, 1}, 1),
        {SymbolicPoint::blade_point(t[0]), SymbolicPoint::blade_point(t[1]), SymbolicPoint::blade_point(t[2])});
    EXPECT_FALSE(crossing);
  }
}

// Two crossings of strip triangles that share an edge cancel; any other second crossing stays
// (for the cutter to refuse); a single crossing gives its parameter.
TEST(StripCrossing, TwoCrossingsOfTrianglesSharingAnEdgeCancelOthersDoNot) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(1, 1, 0);
  SweptSurface folded;
  // The second triangle lies back over the first across their shared edge a-c: a fold.
  folded.triangles = {{a, b, c}, {a, c, Eigen::Vector3d(1, 0, 0.01)}};
  const auto p = SymbolicPoint::mesh_node({0.7, 0.2, -1}, 0), q = SymbolicPoint::mesh_node({0.7, 0.2, 1}, 1);
  EXPECT_EQ(strip_crossing(p, q, folded).crossings, 0);
  // The same two sheets, not sharing an edge (the second moved off by 1e-3): two crossings.
  SweptSurface apart;
  apart.triangles = {{a, b, c},
                     {a + Eigen::Vector3d(0, 0, 1e-3), c + Eigen::Vector3d(0, 0, 1e-3),
                      Eigen::Vector3d(1, 0, 0.011)}};
  EXPECT_EQ(strip_crossing(p, q, apart).crossings, 2);
  // One sheet: one crossing at the plane z = 0, half way along the segment.
  SweptSurface single;
  single.triangles = {{a, b, c}};
  const StripCrossing once = strip_crossing(p, q, single);
  EXPECT_EQ(once.crossings, 1);
  EXPECT_DOUBLE_EQ(once.parameter, 0.5);
}

}  // namespace
}  // namespace softcut::cutting
