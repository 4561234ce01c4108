#include "softcut/cutting/segment_triangle.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "softcut/cutting/blade.h"

namespace softcut::cutting {
namespace {

const std::array<Vec3, 3> kTriangle{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};

TEST(SegmentTriangle, TransversalCrossingAndItsParameter) {
  const auto contact = segment_triangle_contact(Vec3(0.2, 0.3, -1), Vec3(0.2, 0.3, 3), kTriangle);
  ASSERT_EQ(contact.kind, ContactKind::crossing);
  EXPECT_NEAR(contact.parameter, 0.25, 1e-15);  // one rounding of 1 / 4
}

TEST(SegmentTriangle, MissesAreExact) {
  EXPECT_EQ(segment_triangle_contact(Vec3(0.2, 0.3, 0.5), Vec3(0.2, 0.3, 3), kTriangle).kind,
            ContactKind::miss);
  EXPECT_EQ(segment_triangle_contact(Vec3(0.8, 0.8, -1), Vec3(0.8, 0.8, 1), kTriangle).kind,
            ContactKind::miss);
  // Just outside the hypotenuse x + y = 1 by one ulp.
  const double x = 0.5, y = std::nextafter(0.5, 1.0);
  EXPECT_EQ(segment_triangle_contact(Vec3(x, y, -1), Vec3(x, y, 1), kTriangle).kind,
            ContactKind::miss);
}

TEST(SegmentTriangle, DegenerateContactsAreReportedNotGuessed) {
  // Through the hypotenuse exactly, through a corner, an end on the plane inside the triangle,
  // and an edge lying in the plane.
  EXPECT_EQ(segment_triangle_contact(Vec3(0.5, 0.5, -1), Vec3(0.5, 0.5, 1), kTriangle).kind,
            ContactKind::degenerate);
  EXPECT_EQ(segment_triangle_contact(Vec3(0, 0, -1), Vec3(0, 0, 1), kTriangle).kind,
            ContactKind::degenerate);
  EXPECT_EQ(segment_triangle_contact(Vec3(0.2, 0.2, 0), Vec3(0.2, 0.2, 1), kTriangle).kind,
            ContactKind::degenerate);
  EXPECT_EQ(segment_triangle_contact(Vec3(0.1, 0.1, 0), Vec3(0.2, 0.3, 0), kTriangle).kind,
            ContactKind::degenerate);
  // In the plane but apart from the triangle: a miss (separated beyond the hypotenuse, and
  // beyond the edge y = 0).
  EXPECT_EQ(segment_triangle_contact(Vec3(0.9, 0.9, 0), Vec3(2, 0.5, 0), kTriangle).kind,
            ContactKind::miss);
  EXPECT_EQ(segment_triangle_contact(Vec3(-1, -0.1, 0), Vec3(2, -0.2, 0), kTriangle).kind,
            ContactKind::miss);
  // In the plane, crossing it, or touching a corner: degenerate.
  EXPECT_EQ(segment_triangle_contact(Vec3(-1, 0.2, 0), Vec3(2, 0.2, 0), kTriangle).kind,
            ContactKind::degenerate);
  EXPECT_EQ(segment_triangle_contact(Vec3(1, 0, 0), Vec3(2, 0, 0), kTriangle).kind,
            ContactKind::degenerate);
  // An end on the plane but outside the triangle is a miss.
  EXPECT_EQ(segment_triangle_contact(Vec3(2, 2, 0), Vec3(2, 2, 1), kTriangle).kind,
            ContactKind::miss);
}

// A segment crossing the shared diagonal of two strip triangles is degenerate for both; a
// segment crossing just beside it crosses exactly one of them.
TEST(SegmentTriangle, StripTrianglesShareTheirDiagonalConsistently) {
  const SweptSurface strip =
      sweep(BladePose{{Vec3(0, 0, 0), Vec3(1, 0, 0)}}, BladePose{{Vec3(0, 1, 0), Vec3(1, 1, 0)}});
  ASSERT_EQ(strip.triangles.size(), 2u);
  std::mt19937 random(3);
  std::uniform_real_distribution<double> uniform(0.01, 0.99);
  for (int sample = 0; sample < 2000; ++sample) {
    const Vec3 at(uniform(random), uniform(random), 0);
    int crossings = 0, degenerate = 0;
    for (const auto& t : strip.triangles) {
      const auto kind = segment_triangle_contact(at - Vec3(0, 0, 1), at + Vec3(0, 0, 1), t).kind;
      crossings += kind == ContactKind::crossing;
      degenerate += kind == ContactKind::degenerate;
    }
    EXPECT_EQ(crossings + degenerate / 2, 1) << at.transpose();
  }
  for (const auto& t : strip.triangles)
    EXPECT_EQ(segment_triangle_contact(Vec3(0.5, 0.5, -1), Vec3(0.5, 0.5, 1), t).kind,
              ContactKind::degenerate);
}

TEST(Blade, SweepBuildsAConsistentlyOrientedStripAndRejectsBadPoses) {
  const BladePose from{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0.5)}};
  const BladePose to{{Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(2, 1, 0.5)}};
  const SweptSurface strip = sweep(from, to);
  ASSERT_EQ(strip.triangles.size(), 4u);
  // Every interior edge is traversed once in each direction.
  std::map<std::pair<std::array<double, 3>, std::array<double, 3>>, int> directed;
  auto key = [](const Vec3& v) { return std::array<double, 3>{v.x(), v.y(), v.z()}; };
  for (const auto& t : strip.triangles)
    for (int k = 0; k < 3; ++k)
      ++directed[{key(t[static_cast<std::size_t>(k)]),
                  key(t[static_cast<std::size_t>((k + 1) % 3)])}];
  for (const auto& [edge, count] : directed) EXPECT_EQ(count, 1);
  EXPECT_TRUE(strip.bounds.contains(Vec3(2, 1, 0.5)));
  EXPECT_THROW(sweep(BladePose{{Vec3(0, 0, 0)}}, BladePose{{Vec3(0, 1, 0)}}),
               std::invalid_argument);
  EXPECT_THROW(sweep(from, BladePose{{Vec3(0, 1, 0), Vec3(1, 1, 0)}}), std::invalid_argument);
  EXPECT_THROW(sweep(from, BladePose{{Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(NAN, 0, 0)}}),
               std::invalid_argument);
}

// A blade that turns about its direction of travel sweeps a twisted (bilinear) quad per segment.
// Its strip is cut along the segment into 2^k pieces until each piece's two triangles fold from
// the bilinear surface by at most 1/64 of the step's travel (blade.h); a planar quad stays whole.
TEST(Blade, ATwistedStepIsCutIntoPiecesThatStayCloseToTheSweptSurface) {
  const BladePose from{{Vec3(-3, 0, 0), Vec3(3, 0, 0)}};
  // A planar step (a translation within the blade's plane and across it) is not split.
  EXPECT_EQ(sweep(from, BladePose{{Vec3(-3, 0.2, 0.1), Vec3(3, 0.2, 0.1)}}).triangles.size(), 2u);
  for (const double turn : {0.005, 0.035, 0.2, 1.0}) {
    // The blade advances 0.2 along y while it turns by `turn` radians about y: its ends move
    // by 3 turn across the plane, the fold of one undivided quad.
    const Eigen::AngleAxisd rotation(turn, Vec3::UnitY());
    const BladePose to{{Vec3(0, 0.2, 0) + rotation * Vec3(-3, 0, 0), Vec3(0, 0.2, 0) + rotation * Vec3(3, 0, 0)}};
    const SweptSurface strip = sweep(from, to);
    const std::size_t pieces = strip.triangles.size() / 2;
    ASSERT_EQ(strip.front.size(), pieces);
    EXPECT_TRUE(std::has_single_bit(pieces)) << pieces;
    EXPECT_LE(pieces, 64u);
    // The strip starts and ends at the poses' points, exactly.
    EXPECT_EQ(strip.triangles.front()[0], from.points[0]);
    EXPECT_EQ(strip.triangles.back()[1], to.points[1]);
    EXPECT_EQ(strip.front.front()[0], to.points[0]);
    EXPECT_EQ(strip.front.back()[1], to.points[1]);
    // The bilinear surface P(u, s) against the strip, sampled: the distance of each sample to
    // the nearest strip triangle's plane, within that triangle's piece.
    const double travel = 0.5 * ((to.points[0] - from.points[0]).norm() + (to.points[1] - from.points[1]).norm());
    double worst = 0.0;
    for (int i = 0; i <= 200; ++i)
      for (int j = 0; j <= 20; ++j) {
        const double u = i / 200.0, s = j / 20.0;
        const Vec3 p = (1 - s) * ((1 - u) * from.points[0] + u * from.points[1]) +
                       s * ((1 - u) * to.points[0] + u * to.points[1]);
        const std::size_t piece = std::min(pieces - 1, static_cast<std::size_t>(u * static_cast<double>(pieces)));
        double nearest = std::numeric_limits<double>::infinity();
        for (std::size_t k = 2 * piece; k < 2 * piece + 2; ++k) {
          const auto& [a, b, c] = strip.triangles[k];
          const Vec3 normal = (b - a).cross(c - a).normalized();
          nearest = std::min(nearest, std::abs(normal.dot(p - a)));
        }
        worst = std::max(worst, nearest);
      }
    // The fold |w . n| du / 4 bounds the deviation within a piece (the sampled maximum), up to
    // the normal of each triangle differing from the piece's middle one: 1/64 of the travel with
    // a 10 % allowance, unless the 64-piece cap was reached.
    if (pieces < 64) {
      EXPECT_LE(worst, 1.1 * travel / 64.0) << "turn " << turn << ", " << pieces << " pieces";
    }
    if (turn >= 0.035) {
      EXPECT_GT(pieces, 1u) << "turn " << turn;
    }
  }
}

}  // namespace
}  // namespace softcut::cutting
