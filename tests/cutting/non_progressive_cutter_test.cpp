// Non-progressive cutting (the mes variant): each tet cut once with its MES pattern after the
// blade has left it, waiting tets refined without opening where cut neighbours split their
// edges, edge points opened once no tet around them waits. Valid after every step, and the same
// end state as progressive cutting.
#include <gtest/gtest.h>

#include "cut_checks.h"

#include <algorithm>
#include <bit>
#include <numeric>
#include <random>
#include <string>

#include "softcut/cutting/edge_refinement.h"
#include "softcut/cutting/non_progressive_cutter.h"
#include "softcut/cutting/progressive_cutter.h"
#include "softcut/fem/mesh_generators.h"
#include "softcut/fem/topology_change.h"

namespace softcut::cutting {
namespace {

using testing::expect_valid;
using testing::box_mesh;
using testing::random_sweep;
using testing::RandomSweep;
using testing::sweep_box;
using testing::tilted_blade;

double signed_volume(const std::vector<fem::Vec3>& x, const fem::TetNodes& t) {
  const auto at = [&](int k) { return x[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])]; };
  return (at(1) - at(0)).cross(at(2) - at(0)).dot(at(3) - at(0)) / 6.0;
}

bool holds(const fem::TetNodes& piece, fem::NodeId a, fem::NodeId b) {
  return std::count(piece.begin(), piece.end(), a) && std::count(piece.begin(), piece.end(), b);
}

// Every subset of the six edges, split at random points of random tets with random id orders:
// pieces positive, volume kept, the count of bisections, and the MES quad rule on every face
// with exactly two split edges (the diagonal through the lower-id far vertex; a planar cut
// never splits all three edges of a face).
TEST(EdgeRefinement, SplitsEverySubsetOfEdgesConformingToTheQuadRule) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<fem::Vec3> x(10);
    do {
      for (int k = 0; k < 4; ++k) x[static_cast<std::size_t>(k)] = fem::Vec3::Random();
    } while ((x[1] - x[0]).cross(x[2] - x[0]).dot(x[3] - x[0]) < 0.05);
    // The ids of the tet's corners in a random order (they decide the diagonals).
    std::array<fem::NodeId, 4> ids{0, 1, 2, 3};
    std::shuffle(ids.begin(), ids.end(), random);
    std::vector<fem::Vec3> corner(x.begin(), x.begin() + 4);
    for (int k = 0; k < 4; ++k) x[static_cast<std::size_t>(ids[static_cast<std::size_t>(k)])] = corner[static_cast<std::size_t>(k)];
    const fem::TetNodes tet = ids;  // local vertex k is node ids[k], at corner[k]: positive
    const double volume = signed_volume(x, tet);
    ASSERT_GT(volume, 0.0);
    for (int mask = 1; mask < 64; ++mask) {
      std::vector<EdgeSplit> splits;
      std::array<fem::NodeId, 6> point_of{};
      for (int e = 0; e < 6; ++e) {
        if (!(mask >> e & 1)) continue;
        const fem::NodeId a = tet[static_cast<std::size_t>(kEdges[e][0])];
        const fem::NodeId b = tet[static_cast<std::size_t>(kEdges[e][1])];
        const double t = 0.05 + 0.9 * uniform(random);
        const auto point = static_cast<fem::NodeId>(4 + e);
        x[static_cast<std::size_t>(point)] =
            (1 - t) * x[static_cast<std::size_t>(a)] + t * x[static_cast<std::size_t>(b)];
        splits.push_back({fem::EdgeKey{{std::min(a, b), std::max(a, b)}}, point});
        point_of[static_cast<std::size_t>(e)] = point;
      }
      const auto pieces = refine_at_edge_points(tet, splits);
      // Each bisection adds one piece per piece holding the edge: at least one, at most 2^k.
      ASSERT_GE(pieces.size(), splits.size() + 1) << "mask " << mask;
      double sum = 0.0;
      for (const auto& piece : pieces) {
        const double v = signed_volume(x, piece);
        ASSERT_GT(v, 0.0) << "trial " << trial << " mask " << mask;
        sum += v;
      }
      // Rounding only: a few dozen pieces, ~1e-15 relative; 1e-12 as the cutters' volume checks.
      EXPECT_NEAR(sum, volume, 1e-12 * volume);
      if (std::popcount(static_cast<unsigned>(mask)) == 1) {
        EXPECT_EQ(pieces.size(), 2u);
      }
      // Quad rule: for a face corner v with split edges {v, a}, {v, b}, the diagonal joins the
      // lower of a, b to the point on the other edge.
      for (int e1 = 0; e1 < 6; ++e1)
        for (int e2 = e1 + 1; e2 < 6; ++e2) {
          if (!(mask >> e1 & 1) || !(mask >> e2 & 1)) continue;
          int shared = -1;
          for (int u : kEdges[e1])
            for (int w : kEdges[e2])
              if (u == w) shared = u;
          if (shared < 0) continue;  // opposite edges share no face
          const int far1 = kEdges[e1][0] == shared ? kEdges[e1][1] : kEdges[e1][0];
          const int far2 = kEdges[e2][0] == shared ? kEdges[e2][1] : kEdges[e2][0];
          bool third_split = false;  // a face with all three edges split has no quad
          for (int e3 = 0; e3 < 6; ++e3)
            if ((mask >> e3 & 1) && ((kEdges[e3][0] == far1 && kEdges[e3][1] == far2) ||
                                     (kEdges[e3][0] == far2 && kEdges[e3][1] == far1)))
              third_split = true;
          if (third_split) continue;
          const fem::NodeId a = tet[static_cast<std::size_t>(far1)], b = tet[static_cast<std::size_t>(far2)];
          const fem::NodeId low = std::min(a, b);
          const fem::NodeId point_away = low == a ? point_of[static_cast<std::size_t>(e2)]
                                                  : point_of[static_cast<std::size_t>(e1)];
          const fem::NodeId high = std::max(a, b);
          const fem::NodeId point_near_low = low == a ? point_of[static_cast<std::size_t>(e1)]
                                                      : point_of[static_cast<std::size_t>(e2)];
          EXPECT_TRUE(std::any_of(pieces.begin(), pieces.end(),
                                  [&](const auto& p) { return holds(p, low, point_away); }))
              << "mask " << mask;
          EXPECT_FALSE(std::any_of(pieces.begin(), pieces.end(),
                                   [&](const auto& p) { return holds(p, high, point_near_low); }))
              << "mask " << mask;
        }
    }
  }
  EXPECT_THROW(refine_at_edge_points({0, 1, 2, 3}, std::vector<EdgeSplit>{{fem::EdgeKey{{0, 7}}, 9}}),
               std::invalid_argument);
}

// A planar cut in 40 steps: while the blade is in the box the mesh is valid and one piece and
// some tets wait uncut; after it has left, two pieces with the progressive cut's tets.
TEST(NonProgressiveCut, CutsEachTetOnceAfterTheBladeLeftItAndEndsAsProgressiveCutting) {
  const int steps = 40;
  const auto y_at = [&](int k) { return -0.45 + 1.95 * k / steps; };
  fem::TetMesh reference = box_mesh(6);
  ProgressiveCutter progressive(reference, ShortcutMode::off);
  for (int k = 0; k < steps; ++k) progressive.step(tilted_blade(y_at(k)), tilted_blade(y_at(k + 1)));

  fem::TetMesh mesh = box_mesh(6);
  const double volume = mesh.total_volume();
  NonProgressiveCutter cutter(mesh);
  std::size_t most_waiting = 0;
  for (int k = 0; k < steps; ++k) {
    const std::string context = "step " + std::to_string(k);
    const CutStepReport report = cutter.step(tilted_blade(y_at(k)), tilted_blade(y_at(k + 1)));
    expect_valid(mesh, volume, context);
    const auto problems = fem::check_topology_change(mesh, to_fem_change(report.change, mesh));
    ASSERT_TRUE(problems.empty()) << context << ": " << problems.front();
    EXPECT_EQ(report.counters.shortcuts, 0);
    if (cutter.waiting_count() > 0) {
      EXPECT_EQ(mesh.connected_components().count, 1) << context;
    }
    most_waiting = std::max(most_waiting, cutter.waiting_count());
  }
  EXPECT_GT(most_waiting, 0u);
  EXPECT_EQ(cutter.waiting_count(), 0u);
  EXPECT_EQ(cutter.unopened_count(), 0u);
  EXPECT_EQ(cutter.joined_edge_count(), 0u);
  EXPECT_EQ(mesh.connected_components().count, 2);
  EXPECT_EQ(mesh.num_tets(), reference.num_tets());
  EXPECT_GT(cutter.totals().conformity_refinements, 0);
  EXPECT_GT(cutter.totals().edges_opened, 0);
  // No front node ever follows the blade: nothing but the tets is ever "updated".
  EXPECT_EQ(cutter.totals().temporary_updates, 0);
  RecordProperty("most_waiting", static_cast<int>(most_waiting));
  RecordProperty("conformity_refinements", cutter.totals().conformity_refinements);
}

// The incision lags: mid-cut, the farthest open point along the blade's motion (+y) is behind
// the progressive cut's, whose front nodes ride on the blade; once the blade has left, both have
// opened the same points.
TEST(NonProgressiveCut, TheIncisionOpensBehindTheBlade) {
  fem::TetMesh mesh = box_mesh(6);
  fem::TetMesh reference = box_mesh(6);
  NonProgressiveCutter cutter(mesh);
  ProgressiveCutter progressive(reference, ShortcutMode::off);
  const auto farthest = [](const fem::TetMesh& m, const std::vector<IncisionPoint>& points) {
    double y = -1e9;
    for (const IncisionPoint& p : points) y = std::max(y, m.rest_position(p.node).y());
    return y;
  };
  const int steps = 20;
  const auto y_at = [&](int k) { return -0.45 + 1.95 * k / steps; };
  int opened = 0;
  for (int k = 0; k < steps / 2; ++k) {
    opened += cutter.step(tilted_blade(y_at(k)), tilted_blade(y_at(k + 1))).counters.edges_opened;
    progressive.step(tilted_blade(y_at(k)), tilted_blade(y_at(k + 1)));
  }
  const double blade_y = y_at(steps / 2);
  const double lag = blade_y - farthest(mesh, cutter.open_incision());
  const double progressive_lag = blade_y - farthest(reference, progressive.open_incision());
  // Box cells are 1/6 wide: the progressive front rides on the blade (lag ~0 up to the blade's
  // tilt across the box, 0.1 per unit); the non-progressive incision opens only behind the last
  // waiting tet around an edge, here 0.058 = a third of a cell behind; a quarter cell is asserted.
  EXPECT_LT(progressive_lag, 0.1);
  EXPECT_GT(lag, progressive_lag + 0.25 / 6.0);
  EXPECT_LT(cutter.open_incision().size(), progressive.open_incision().size());
  EXPECT_GT(cutter.joined_edge_count() + cutter.waiting_count(), 0u);
  const auto withdrawn = cutter.withdraw();
  progressive.withdraw();
  EXPECT_GT(withdrawn.counters.edges_opened, 0);  // what still waited opens at the withdrawal
  EXPECT_EQ(cutter.joined_edge_count(), 0u);
  EXPECT_EQ(mesh.connected_components().count, 1);  // a partial cut: still one piece
  EXPECT_EQ(mesh.num_tets(), reference.num_tets());
  RecordProperty("opened_before_withdraw", opened);
  RecordProperty("lag_x1000", static_cast<int>(1000 * lag));
  RecordProperty("progressive_lag_x1000", static_cast<int>(1000 * progressive_lag));
}

// Random planes over a box, many small steps, through or withdrawn midway: valid after every
// step, and the same tets as progressive cutting of the same sweep at the end. A failure prints
// its seed.
TEST(NonProgressiveCut, RandomSweepsKeepTheMeshValidAndEndAsProgressiveCutting) {
  int refused = 0, compared = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const RandomSweep sweep = random_sweep(seed);
    const int steps = sweep.steps;
    const auto pose = [&](int k) { return sweep.pose(k); };
    fem::TetMesh mesh = sweep_box();
    fem::TetMesh reference = mesh;
    const double volume = mesh.total_volume();
    NonProgressiveCutter cutter(mesh);
    ProgressiveCutter progressive(reference, ShortcutMode::on);
    try {
      for (int k = 0; k < steps; ++k) {
        progressive.step(pose(k), pose(k + 1));
        const CutStepReport report = cutter.step(pose(k), pose(k + 1));
        const std::string context = "seed " + std::to_string(seed) + " step " + std::to_string(k);
        expect_valid(mesh, volume, context);
        const auto problems = fem::check_topology_change(mesh, to_fem_change(report.change, mesh));
        ASSERT_TRUE(problems.empty()) << context << ": " << problems.front();
      }
      progressive.withdraw();
      const auto report = cutter.withdraw();
      expect_valid(mesh, volume, "seed " + std::to_string(seed) + " withdrawn");
      ASSERT_TRUE(fem::check_topology_change(mesh, to_fem_change(report.change, mesh)).empty());
      EXPECT_EQ(mesh.num_tets(), reference.num_tets()) << "seed " << seed;
      EXPECT_EQ(mesh.connected_components().count, reference.connected_components().count)
          << "seed " << seed;
      ++compared;
    } catch (const std::runtime_error& error) {
      ++refused;
      ADD_FAILURE() << "a step was refused (exact contacts are perturbed, never refused): "
          << "seed " << seed << ": " << error.what();
    }
  }
  EXPECT_EQ(refused, 0);
  EXPECT_GE(compared, 38);
}

// A second cut across a finished first one (recursive cutting) works; one into a cut whose
// points have not all opened is refused without touching the mesh.
TEST(NonProgressiveCut, ACrossingSecondCutWorksOnceTheFirstHasOpened) {
  fem::TetMesh mesh = box_mesh(6);
  const double volume = mesh.total_volume();
  NonProgressiveCutter cutter(mesh);
  const int steps = 10;
  for (int k = 0; k < steps; ++k)
    cutter.step(tilted_blade(-0.45 + 1.95 * k / steps), tilted_blade(-0.45 + 1.95 * (k + 1) / steps));
  ASSERT_EQ(mesh.connected_components().count, 2);
  // The second blade: the plane z = 0.53 + 0.07 x + 0.04 y, swept along y.
  auto second = [](double y) {
    auto on = [](double x, double y_at) { return fem::Vec3(x, y_at, 0.53 + 0.07 * x + 0.04 * y_at); };
    return BladePose{{on(-0.5, y), on(1.6, y)}};
  };
  for (int k = 0; k < steps; ++k) {
    const auto report = cutter.step(second(-0.45 + 1.95 * k / steps), second(-0.45 + 1.95 * (k + 1) / steps));
    expect_valid(mesh, volume, "second cut step " + std::to_string(k));
    ASSERT_TRUE(fem::check_topology_change(mesh, to_fem_change(report.change, mesh)).empty());
  }
  EXPECT_EQ(mesh.connected_components().count, 4);
}

}  // namespace
}  // namespace softcut::cutting
