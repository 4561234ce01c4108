// Cost of one cutter step against mesh size at a fixed, hand-speed blade (issue "Hybrid cutter",
// Benchmark): it must follow the tets the blade touches, not the size of the mesh.
//
// The tissue is a slab of n x n x 3 cubes (18 n^2 tets) of edge h = 0.01 (1 cm cubes: a
// 10 cm .. 75 cm slab), the blade a straight edge through the slab's whole thickness (the tip
// stays outside: tip paths are not built) in a fixed tilted plane, advancing 0.29 h per step
// (3 mm per step, i.e. 0.17 m/s at a 60 Hz haptic-visual loop: hand speed). The blade therefore
// touches the same tets per step whatever n; the counters report them. When the blade reaches
// the far side the mesh is rebuilt outside the timed region.
//
// Run: ./benchmarks/cutting_benchmarks --benchmark_repetitions=3
//        --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "softcut/cutting/cutter_variant.h"
#include "softcut/cutting/tracking_grid.h"
#include "softcut/fem/mesh_generators.h"

namespace {

using softcut::cutting::BladePose;
using softcut::cutting::CutStepReport;
using softcut::cutting::Vec3;

constexpr double kCell = 0.01;
constexpr double kAdvance = 0.29 * kCell;

softcut::fem::TetMesh slab(int n) {
  softcut::fem::BoxMeshSpec spec;
  spec.cells = {n, n, 3};
  spec.max_corner = Vec3(n * kCell, n * kCell, 3 * kCell);
  return softcut::fem::make_box_mesh(spec);
}

// In the plane x = x0 + 0.1 y + 0.05 z (meets no grid vertex), spanning past both faces in z.
BladePose blade_at(int n, double y) {
  const double x0 = (0.5 * n + 0.37) * kCell;
  auto on_plane = [&](double z) { return Vec3(x0 + 0.1 * y + 0.05 * z, y, z); };
  return BladePose{{on_plane(-0.5 * kCell), on_plane(3.6 * kCell)}};
}

// Every named variant (cutter_variant.h) with its default patterns, progressive-ss given the
// current positions every step (the deformed-configuration path: a copy and a scan of all
// nodes), and a progressive variant or the hybrid on the minimal patterns (face rule
// quad-diagonal) instead of its default symmetric ones, to compare the two in one run.
enum class Mode { named, deformed, minimal_patterns };

template <softcut::cutting::CutterVariant variant, Mode mode = Mode::named>
void cutter_step(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  softcut::fem::TetMesh mesh;
  std::unique_ptr<softcut::cutting::Cutter> cutter;
  std::vector<Vec3> current;  // the "deformed" positions: the rest ones, copied per step
  double y = 0;
  auto reset = [&] {
    cutter.reset();
    mesh = slab(n);
    y = -0.2 * kCell;  // the blade starts outside the slab
    std::optional<softcut::cutting::FaceRule> faces;
    if constexpr (mode == Mode::minimal_patterns) faces = softcut::cutting::FaceRule::quad_diagonal;
    cutter = std::make_unique<softcut::cutting::Cutter>(variant, mesh, std::span<const Vec3>{}, 0.0, faces);
  };
  reset();
  double added = 0, removed = 0, steps = 0;
  for (auto _ : state) {
    if (y + kAdvance > (n + 0.2) * kCell) {  // past the far side: start again
      state.PauseTiming();
      reset();
      state.ResumeTiming();
    }
    CutStepReport report;
    if constexpr (mode == Mode::deformed) {
      current.assign(mesh.rest_positions().begin(), mesh.rest_positions().end());
      report = cutter->step(blade_at(n, y), blade_at(n, y + kAdvance), current);
    } else {
      report = cutter->step(blade_at(n, y), blade_at(n, y + kAdvance));
    }
    benchmark::DoNotOptimize(report);
    y += kAdvance;
    added += report.counters.tets_added;
    removed += report.counters.tets_removed;
    ++steps;
  }
  state.counters["tets"] = static_cast<double>(18 * n * n);
  state.counters["added_per_step"] = added / steps;
  state.counters["removed_per_step"] = removed / steps;
}

// 18 n^2 tets: 1 152, 10 368, 41 472, 101 250.
#define SOFTCUT_CUTTER_SIZES ->Arg(8)->Arg(24)->Arg(48)->Arg(75)->Unit(benchmark::kMicrosecond)

using softcut::cutting::CutterVariant;
BENCHMARK(cutter_step<CutterVariant::progressive_ss>) SOFTCUT_CUTTER_SIZES;
BENCHMARK(cutter_step<CutterVariant::progressive_ss_shortcut>) SOFTCUT_CUTTER_SIZES;
BENCHMARK(cutter_step<CutterVariant::progressive_ss, Mode::deformed>) SOFTCUT_CUTTER_SIZES;
BENCHMARK(cutter_step<CutterVariant::progressive_ss, Mode::minimal_patterns>) SOFTCUT_CUTTER_SIZES;
BENCHMARK(cutter_step<CutterVariant::progressive_ss_shortcut, Mode::minimal_patterns>) SOFTCUT_CUTTER_SIZES;
BENCHMARK(cutter_step<CutterVariant::hybrid>) SOFTCUT_CUTTER_SIZES;
BENCHMARK(cutter_step<CutterVariant::hybrid, Mode::minimal_patterns>) SOFTCUT_CUTTER_SIZES;
BENCHMARK(cutter_step<CutterVariant::mes>) SOFTCUT_CUTTER_SIZES;
BENCHMARK(cutter_step<CutterVariant::element_deletion>) SOFTCUT_CUTTER_SIZES;

// Keeping the candidate grid on the current positions, per step, at 18 n^2 tets: following a
// small motion (under the margin: a scan, no refit), following a motion of every node beyond the
// margin (every tet refitted), and rebuilding the grid from scratch.
enum class GridUpdate { follow_small, follow_all_far, rebuild };

template <GridUpdate update>
void grid_update(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const softcut::fem::TetMesh mesh = slab(n);
  std::vector<Vec3> positions(mesh.rest_positions().begin(), mesh.rest_positions().end());
  softcut::cutting::TrackingGrid grid(mesh, positions);
  const double shift = update == GridUpdate::follow_small ? 0.01 * grid.margin() : 2 * grid.margin();
  double sign = 1;
  for (auto _ : state) {
    for (Vec3& p : positions) p.x() += sign * shift;
    sign = -sign;
    if constexpr (update == GridUpdate::rebuild) {
      auto rebuilt = softcut::cutting::SpatialGrid::over_mesh(mesh, positions);
      benchmark::DoNotOptimize(rebuilt);
    } else {
      benchmark::DoNotOptimize(grid.follow(mesh, positions));
    }
  }
  state.counters["tets"] = static_cast<double>(18 * n * n);
}

BENCHMARK(grid_update<GridUpdate::follow_small>)->Arg(8)->Arg(75)->Unit(benchmark::kMicrosecond);
BENCHMARK(grid_update<GridUpdate::follow_all_far>)->Arg(8)->Arg(75)->Unit(benchmark::kMicrosecond);
BENCHMARK(grid_update<GridUpdate::rebuild>)->Arg(8)->Arg(75)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
