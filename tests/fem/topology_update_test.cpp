// The local update of a FemSystem after a cut (FemSystem::apply_topology_change) against a
// FemSystem rebuilt from scratch on the same edited mesh: after random sequences of edits
// (conforming edge bisections, node moves, removed tet regions) and real cuts made by the
// cutter, on box meshes and on the real meshes of ../shared/data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <memory>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "softcut/cutting/mes_through_cut.h"
#include "softcut/cutting/progressive_cutter.h"
#include "softcut/fem/edge_bisection.h"
#include "softcut/fem/fem_system.h"
#include "softcut/fem/integrator.h"
#include "softcut/fem/mesh_generators.h"
#include "softcut/fem/topology_change.h"
#include "softcut/scenes/mesh_reader.h"
#include "test_data.h"

namespace softcut::fem {
namespace {

constexpr double kDt = 1e-2;
const Vec3 kGravity(0.0, 0.0, -9.81);

FemSystemOptions soft_tissue(MassModel mass_model) {
  FemSystemOptions options;
  options.material.youngs_modulus = 2e4;
  options.material.poisson_ratio = 0.4;
  options.material.density = 1000.0;
  options.mass_model = mass_model;
  options.damping = {.mass_coefficient = 0.5, .stiffness_coefficient = 1e-3};
  options.loads.gravity = kGravity;
  options.loads.nodal_forces = {{1, Vec3(0.0, 3.0, 0.0)}};
  options.num_threads = 2;
  return options;
}

double max_abs(const double* values, Eigen::Index count) {
  return count == 0 ? 0.0 : Eigen::Map<const Eigen::VectorXd>(values, count).cwiseAbs().maxCoeff();
}

// max |a - b| over max |b|: "to 1e-12 relative" below means this ratio.
double relative_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double scale = b.size() == 0 ? 0.0 : b.cwiseAbs().maxCoeff();
  const double difference = a.size() == 0 ? 0.0 : (a - b).cwiseAbs().maxCoeff();
  return scale > 0.0 ? difference / scale : difference;
}

// A simulation whose FemSystem is updated locally after each edit, with the constraints the
// coupling would give it: nodes fixed from the start, and new nodes all of whose parents are
// fixed.
class LocallyUpdated {
 public:
  LocallyUpdated(TetMesh& mesh, const FemSystemOptions& options, const std::vector<NodeId>& fixed_nodes,
                 const std::string& solver, const std::string& integrator = "backward-euler")
      : mesh_(mesh), options_(options), solver_(solver), integrator_name_(integrator) {
    system_ = std::make_unique<FemSystem>(mesh, options);
    fixed_.assign(mesh.num_nodes(), 0);
    for (NodeId node : fixed_nodes) fixed_[static_cast<std::size_t>(node)] = 1;
    system_->constraints().fix(mesh, fixed_nodes);
    integrator_ = make_integrator(integrator_name_, integrator_options());
    state_ = make_rest_state(mesh);
  }

  IntegratorOptions integrator_options() const {
    IntegratorOptions options;
    options.linear_solver = solver_;
    options.linear_solver_options.relative_tolerance = 1e-11;
    // Modify factors in place whenever the change allows it (on these small meshes the cost
    // model would mostly refactorise), so that the comparisons with a rebuild check that path.
    options.linear_solver_options.max_modification_cost_ratio = 1e9;
    return options;
  }

  TopologyUpdateReport apply(const TopologyChange& change) {
    const TopologyUpdateReport report = system_->apply_topology_change(change);
    carry_node_vector(change, state_.positions);
    carry_node_vector(change, state_.velocities);
    fixed_.resize(mesh_.num_nodes(), 0);
    for (const NodePlacement& p : change.new_nodes) {
      bool all_fixed = true;
      for (int i = 0; i < p.num_parents; ++i) all_fixed = all_fixed && fixed_[static_cast<std::size_t>(p.parents[static_cast<std::size_t>(i)])];
      if (!all_fixed) continue;
      fixed_[static_cast<std::size_t>(p.node)] = 1;
      system_->constraints().constrain_like(mesh_, p.node, p.parents[0]);
    }
    system_->constraints().apply_positions(mesh_, state_.time, state_.positions);
    integrator_->notify_topology_change(report.pattern_changed);
    return report;
  }

  void step() { integrator_->step(*system_, state_, kDt); }

  // Everything the system holds, and one step of the integrator from the current state, against a
  // system rebuilt on the mesh. Tolerances: the pattern and entry indices must be identical;
  // values to 1e-12 relative (the bound; local and rebuilt sum the same terms in the
  // same order, so they agree far closer); the step to `solution_tolerance`.
  void expect_matches_rebuild(const std::string& context, double solution_tolerance) {
    SCOPED_TRACE(context);
    FemSystem rebuilt(mesh_, options_);
    std::vector<NodeId> fixed_nodes;
    for (std::size_t node = 0; node < fixed_.size(); ++node)
      if (fixed_[node]) fixed_nodes.push_back(static_cast<NodeId>(node));
    rebuilt.constraints().fix(mesh_, fixed_nodes);
    ASSERT_EQ(system_->constraints().constrained_nodes(), rebuilt.constraints().constrained_nodes());

    const StiffnessPattern& local = system_->assembler().pattern();
    const StiffnessPattern& fresh = rebuilt.assembler().pattern();
    ASSERT_EQ(local.num_dofs(), fresh.num_dofs());
    ASSERT_EQ(local.row_offsets(), fresh.row_offsets());
    ASSERT_EQ(local.column_indices(), fresh.column_indices());
    for (int dof = 0; dof < fresh.num_dofs(); ++dof) ASSERT_EQ(local.diagonal_entry(dof), fresh.diagonal_entry(dof));
    for (int e = 0; e < fresh.num_entries(); ++e) ASSERT_EQ(local.transposed_entry(e), fresh.transposed_entry(e)) << e;
    ASSERT_EQ(local.num_tet_slots(), mesh_.tet_slot_count());
    mesh_.for_each_tet([&](TetId tet, const TetNodes&) { ASSERT_EQ(local.tet_entries(tet), fresh.tet_entries(tet)) << tet; });

    EXPECT_LE(relative_difference(system_->mass().lumped(), rebuilt.mass().lumped()), 1e-12);
    if (options_.mass_model == MassModel::consistent) {
      const SparseMatrix& a = system_->mass().consistent();
      const SparseMatrix& b = rebuilt.mass().consistent();
      ASSERT_EQ(a.nonZeros(), b.nonZeros());
      const Eigen::Map<const Eigen::VectorXd> va(a.valuePtr(), a.nonZeros()), vb(b.valuePtr(), b.nonZeros());
      EXPECT_LE((va - vb).cwiseAbs().maxCoeff(), 1e-12 * max_abs(b.valuePtr(), b.nonZeros()));
    }
    EXPECT_LE(relative_difference(system_->external_forces(), rebuilt.external_forces()), 1e-12);

    SparseMatrix local_stiffness = local.make_matrix(), fresh_stiffness = fresh.make_matrix();
    ElasticForces local_forces, fresh_forces;
    system_->assembler().assemble_tangent(state_.positions, system_->stiffness_mode(), local_forces, local_stiffness);
    rebuilt.assembler().assemble_tangent(state_.positions, rebuilt.stiffness_mode(), fresh_forces, fresh_stiffness);
    const Eigen::Map<const Eigen::VectorXd> ka(local_stiffness.valuePtr(), local_stiffness.nonZeros());
    const Eigen::Map<const Eigen::VectorXd> kb(fresh_stiffness.valuePtr(), fresh_stiffness.nonZeros());
    EXPECT_LE((ka - kb).cwiseAbs().maxCoeff(), 1e-12 * max_abs(kb.data(), kb.size()));
    EXPECT_LE(relative_difference(local_forces.forces, fresh_forces.forces), 1e-12);
    EXPECT_NEAR(local_forces.elastic_energy, fresh_forces.elastic_energy, 1e-12 * std::abs(fresh_forces.elastic_energy));

    FemState fresh_state = state_;
    auto fresh_integrator = make_integrator(integrator_name_, integrator_options());
    fresh_integrator->step(rebuilt, fresh_state, kDt);
    const Eigen::VectorXd start_velocities = state_.velocities;
    step();
    const double velocity_change = (fresh_state.velocities - start_velocities).norm();
    EXPECT_LE((state_.velocities - fresh_state.velocities).norm(), solution_tolerance * velocity_change);
    EXPECT_LE((state_.positions - fresh_state.positions).norm(), solution_tolerance * kDt * velocity_change);
  }

  FemSystem& system() { return *system_; }
  FemState& state() { return state_; }
  const Integrator& integrator() const { return *integrator_; }

 private:
  TetMesh& mesh_;
  FemSystemOptions options_;
  std::string solver_;
  std::string integrator_name_;
  std::unique_ptr<FemSystem> system_;
  std::unique_ptr<Integrator> integrator_;
  FemState state_;
  std::vector<char> fixed_;
};

// The direct solvers solve the same matrix (bitwise) in the same way; 1e-9 leaves room for the
// rounding of a solve (~condition number times 1e-16). The iterative ones stop at a relative
// residual of 1e-11, so their solutions may differ by about the condition number times that.
double solution_tolerance(const std::string& solver) { return solver.rfind("pcg", 0) == 0 ? 1e-6 : 1e-9; }

// ---- Random edits, made as a cutter would make them: edit the mesh, then describe the edit ----

// Splits a random edge at a random t in every tet around it (a conforming bisection).
TopologyChange bisect_random_edge(TetMesh& mesh, std::mt19937& rng) {
  const std::vector<TetId> live = mesh.live_tets();
  const TetId tet = live[std::uniform_int_distribution<std::size_t>(0, live.size() - 1)(rng)];
  const EdgeKey edge = edge_key_of(mesh.tet(tet), std::uniform_int_distribution<int>(0, 5)(rng));
  const double t = std::uniform_real_distribution<double>(0.3, 0.7)(rng);
  return bisect_edge(mesh, edge, t);
}

// Moves a random node a tenth of the way to a neighbour (snapping), if its tets stay well shaped.
TopologyChange move_random_node(TetMesh& mesh, std::mt19937& rng) {
  TopologyChange change;
  change.first_new_node = static_cast<NodeId>(mesh.num_nodes());
  const std::vector<TetId> live = mesh.live_tets();
  for (int attempt = 0; attempt < 50; ++attempt) {
    const TetNodes& nodes = mesh.tet(live[std::uniform_int_distribution<std::size_t>(0, live.size() - 1)(rng)]);
    const NodeId node = nodes[0], toward = nodes[1];
    const Vec3 moved = 0.9 * mesh.rest_position(node) + 0.1 * mesh.rest_position(toward);
    bool well_shaped = true;
    for (TetId tet : mesh.tets_of_node(node)) {
      std::array<Vec3, 4> p;
      for (int k = 0; k < 4; ++k) p[static_cast<std::size_t>(k)] = mesh.rest_position(mesh.tet(tet)[static_cast<std::size_t>(k)]);
      for (int k = 0; k < 4; ++k)
        if (mesh.tet(tet)[static_cast<std::size_t>(k)] == node) p[static_cast<std::size_t>(k)] = moved;
      well_shaped = well_shaped && signed_tet_volume(p[0], p[1], p[2], p[3]) > 0.3 * mesh.signed_volume(tet);
    }
    if (!well_shaped) continue;
    mesh.set_rest_position(node, moved);
    change.moved_nodes.push_back(NodePlacement::on_edge(node, node, toward, 0.1));
    return change;
  }
  return change;
}

Vec3 rest_centroid(const TetMesh& mesh, TetId tet) {
  Vec3 sum = Vec3::Zero();
  for (NodeId node : mesh.tet(tet)) sum += mesh.rest_position(node);
  return sum / 4.0;
}

// Removes every tet whose centroid lies within `radius` of a random tet's centroid (never all).
TopologyChange remove_random_region(TetMesh& mesh, std::mt19937& rng, double radius) {
  const std::vector<TetId> live = mesh.live_tets();
  const Vec3 centre = rest_centroid(mesh, live[std::uniform_int_distribution<std::size_t>(0, live.size() - 1)(rng)]);
  TopologyChange change;
  change.first_new_node = static_cast<NodeId>(mesh.num_nodes());
  for (TetId tet : live)
    if ((rest_centroid(mesh, tet) - centre).norm() < radius && change.removed_tets.size() + 1 < live.size()) {
      mesh.remove_tet(tet);
      change.removed_tets.push_back(tet);
    }
  return change;
}

std::vector<NodeId> nodes_near_low_x(const TetMesh& mesh, double fraction) {
  double low = 1e300, high = -1e300;
  for (const Vec3& p : mesh.rest_positions()) {
    low = std::min(low, p.x());
    high = std::max(high, p.x());
  }
  return nodes_in_box(mesh, Vec3(-1e300, -1e300, -1e300), Vec3(low + fraction * (high - low), 1e300, 1e300));
}

TetMesh small_box() {
  BoxMeshSpec spec;
  spec.max_corner = Vec3(2.0, 1.0, 1.0);
  spec.cells = {4, 2, 2};
  return make_box_mesh(spec);
}

struct EditCase {
  std::string solver;
  MassModel mass_model;
};
void PrintTo(const EditCase& c, std::ostream* out) {
  *out << c.solver << (c.mass_model == MassModel::lumped ? " lumped" : " consistent");
}

class RandomEdits : public ::testing::TestWithParam<EditCase> {};

TEST_P(RandomEdits, LocallyUpdatedSystemEqualsARebuildAfterEveryEdit) {
  TetMesh mesh = small_box();
  LocallyUpdated sim(mesh, soft_tissue(GetParam().mass_model), nodes_near_low_x(mesh, 0.0), GetParam().solver);
  for (int k = 0; k < 3; ++k) sim.step();  // a deformed, moving state
  std::mt19937 rng(20261212);
  int pattern_changes = 0;
  for (int edit = 0; edit < 24; ++edit) {
    const int kind = edit % 4;
    const TopologyChange change = kind == 3 ? remove_random_region(mesh, rng, 0.3)
                                  : kind == 2 ? move_random_node(mesh, rng)
                                              : bisect_random_edge(mesh, rng);
    const auto analyses_before = sim.integrator().linear_solver()->counters().symbolic_analyses;
    const std::vector<int> columns_before = sim.system().assembler().pattern().column_indices();
    const std::size_t nodes_before = mesh.num_nodes();
    const TopologyUpdateReport report = sim.apply(change);
    // Counters: rest data only where the shape is new; rows only of the rewritten nodes. The
    // pattern changes with new nodes or when an edge disappears (a bisected edge always does; a
    // removed region may leave every edge in some other tet); a moved node never changes it.
    std::size_t expected_recomputed = change.added_tets.size();
    for (const NodePlacement& moved : change.moved_nodes) expected_recomputed += mesh.tets_of_node(moved.node).size();
    EXPECT_EQ(report.tets_recomputed, expected_recomputed);
    const bool pattern_changed =
        mesh.num_nodes() != nodes_before || sim.system().assembler().pattern().column_indices() != columns_before;
    EXPECT_EQ(report.pattern_changed, pattern_changed);
    EXPECT_EQ(report.rows_patched > 0, pattern_changed);
    EXPECT_LT(report.rows_patched, static_cast<int>(3 * mesh.num_nodes()));
    if (kind != 3) {
      EXPECT_EQ(pattern_changed, kind != 2);
    }
    pattern_changes += pattern_changed ? 1 : 0;
    sim.expect_matches_rebuild("edit " + std::to_string(edit) + " kind " + std::to_string(kind),
                               solution_tolerance(GetParam().solver));
    // Direct solvers re-analyse exactly when the pattern changed.
    if (GetParam().solver == "cholmod" || GetParam().solver == "eigen-ldlt") {
      EXPECT_EQ(sim.integrator().linear_solver()->counters().symbolic_analyses - analyses_before,
                pattern_changed ? 1 : 0);
    }
  }
  EXPECT_GE(pattern_changes, 12);  // every bisection at least
  EXPECT_EQ(sim.integrator().linear_solver()->counters().topology_changes, 24);
  // cholmod and pcg-factor answer every change with an in-place modification or a full
  // factorisation (on this small box most changes touch more than 10% of the rows).
  if (GetParam().solver == "cholmod" || GetParam().solver == "pcg-factor") {
    const LinearSolverCounters& counters = sim.integrator().linear_solver()->counters();
    EXPECT_EQ(counters.factor_modifications + counters.full_refactorizations, 24);
  }
}

INSTANTIATE_TEST_SUITE_P(Solvers, RandomEdits,
                         ::testing::Values(EditCase{"cholmod", MassModel::lumped},
                                           EditCase{"cholmod", MassModel::consistent},
                                           EditCase{"eigen-ldlt", MassModel::lumped},
                                           EditCase{"pcg-factor", MassModel::consistent},
                                           EditCase{"pcg-jacobi", MassModel::lumped}),
                         [](const auto& info) {
                           std::string name = info.param.solver + (info.param.mass_model == MassModel::lumped ? "_lumped" : "_consistent");
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// pcg-factor keeps the factor of its first matrix; after a change that keeps the pattern (a
// moved node) the values of the touched rows changed, and it modifies its factor in those rows
// in place instead of refactorising (the change touches a few nodes of the 225, under the 10%
// limit past which it would refactorise).
TEST(TopologyUpdate, PcgFactorModifiesItsPreconditionerAfterAChangeThatKeepsThePattern) {
  TetMesh mesh = make_box_mesh(BoxMeshSpec{.max_corner = Vec3(2.0, 1.0, 1.0), .cells = {8, 4, 4}});
  LocallyUpdated sim(mesh, soft_tissue(MassModel::lumped), nodes_near_low_x(mesh, 0.0), "pcg-factor");
  sim.step();
  sim.step();
  const LinearSolverCounters before = sim.integrator().linear_solver()->counters();
  EXPECT_EQ(before.numeric_factorizations, 1);  // kept across steps
  std::mt19937 rng(7);
  const TopologyUpdateReport report = sim.apply(move_random_node(mesh, rng));
  ASSERT_FALSE(report.pattern_changed);
  sim.step();
  sim.step();
  const LinearSolverCounters after = sim.integrator().linear_solver()->counters();
  EXPECT_EQ(after.numeric_factorizations, 1);
  EXPECT_EQ(after.factor_modifications, 1);
  EXPECT_EQ(after.full_refactorizations, 0);
  EXPECT_GT(after.rows_modified, 0);
  EXPECT_EQ(after.symbolic_analyses, before.symbolic_analyses);
}

// Every integrator keeps working after changes that add nodes, and its next step equals that of
// a fresh integrator on a rebuilt system: both start from the same state with nothing kept
// (the notified integrator dropped its caches), so they agree to rounding; 1e-8 relative leaves
// room for the adaptive steps of sundials-arkode.
class IntegratorsAfterAChange : public ::testing::TestWithParam<std::string> {};

TEST_P(IntegratorsAfterAChange, NextStepEqualsAFreshIntegratorsOnARebuild) {
  TetMesh mesh = small_box();
  FemSystemOptions options = soft_tissue(MassModel::lumped);
  options.damping.stiffness_coefficient = 0.0;  // explicit integrators support mass damping only
  LocallyUpdated sim(mesh, options, nodes_near_low_x(mesh, 0.0), "cholmod", GetParam());
  sim.step();
  sim.step();
  std::mt19937 rng(5);
  for (int edit = 0; edit < 3; ++edit) {
    sim.apply(edit == 1 ? move_random_node(mesh, rng) : bisect_random_edge(mesh, rng));
    sim.expect_matches_rebuild("edit " + std::to_string(edit), 1e-8);
    ASSERT_EQ(sim.state().positions.size(), static_cast<Eigen::Index>(3 * mesh.num_nodes()));
    sim.step();
  }
}

INSTANTIATE_TEST_SUITE_P(Integrators, IntegratorsAfterAChange,
                         ::testing::Values("backward-euler-newton", "symplectic-euler", "central-difference",
                                           "sundials-arkode"),
                         [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// ---- Real cuts made by the cutter ----

struct PlanarBlade {
  Vec3 centre, along, across;
  double reach = 0;
  cutting::BladePose at(double s) const {
    return cutting::BladePose{{centre + s * across - reach * along, centre + s * across + reach * along}};
  }
};

// A blade in a tilted plane through the mesh's middle (offset a little along x so that it meets
// no vertex of a box mesh), the one the cutter's own real-mesh tests sweep.
PlanarBlade blade_through_middle(const TetMesh& mesh, double offset) {
  Eigen::AlignedBox3d bounds;
  bounds.setEmpty();
  for (const Vec3& x : mesh.rest_positions()) bounds.extend(x);
  const Vec3 normal = Vec3(0.31, 0.83, 0.46).normalized();
  const Vec3 along = normal.unitOrthogonal();
  return {bounds.center() + offset * bounds.sizes().x() * Vec3::UnitX(), along, normal.cross(along),
          bounds.sizes().norm()};
}

std::vector<Vec3> as_points(const Eigen::VectorXd& positions) {
  std::vector<Vec3> points(static_cast<std::size_t>(positions.size() / 3));
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = positions.segment<3>(3 * static_cast<Eigen::Index>(i));
  return points;
}

// A progressive cut in `steps` blade steps, at the current (deformed) shape if `deformed`, else at
// the rest shape, comparing with a rebuild after each; then a few bisections of the cut mesh.
// Returns the number of pieces.
int cut_progressively_and_compare(TetMesh& mesh, int steps, double offset, bool deformed, const std::string& solver) {
  LocallyUpdated sim(mesh, soft_tissue(MassModel::lumped), nodes_near_low_x(mesh, 0.1), solver);
  sim.step();
  const PlanarBlade blade = blade_through_middle(mesh, offset);
  cutting::ProgressiveCutter cutter(mesh, cutting::ShortcutMode::on,
                                    deformed ? as_points(sim.state().positions) : std::vector<Vec3>{});
  int moved = 0;
  for (int k = 0; k <= steps; ++k) {
    const std::vector<Vec3> current = deformed ? as_points(sim.state().positions) : std::vector<Vec3>{};
    const cutting::CutStepReport step =
        k < steps ? cutter.step(blade.at(-blade.reach + 2 * blade.reach * k / steps),
                                blade.at(-blade.reach + 2 * blade.reach * (k + 1) / steps), current)
                  : cutter.withdraw();
    const TopologyChange change = cutting::to_fem_change(step.change, mesh);
    moved += static_cast<int>(change.moved_nodes.size());
    sim.apply(change);
    sim.expect_matches_rebuild("cut step " + std::to_string(k), solution_tolerance(solver));
    if (::testing::Test::HasFatalFailure()) return -1;
  }
  // How many snapped (moved) nodes the cutter's steps carried, for the record.
  ::testing::Test::RecordProperty("moved_nodes", moved);
  std::mt19937 rng(99);
  for (int edit = 0; edit < 3; ++edit) {
    sim.apply(bisect_random_edge(mesh, rng));
    sim.expect_matches_rebuild("bisection after the cut " + std::to_string(edit), solution_tolerance(solver));
  }
  return mesh.connected_components().count;
}

TEST(TopologyUpdate, ProgressiveCutOfABoxMatchesARebuildAfterEveryStep) {
  BoxMeshSpec spec;
  spec.max_corner = Vec3(2.0, 1.0, 1.0);
  spec.cells = {6, 3, 3};
  TetMesh mesh = make_box_mesh(spec);
  EXPECT_EQ(cut_progressively_and_compare(mesh, 8, 0.013, true, "cholmod"), 2);
}

// One MES through-cut separates a box; the piece with no fixed node then falls freely: by
// momentum balance its mass-weighted mean velocity changes by exactly g dt per step (internal
// forces cancel), so no singular solve, and 1e-8 relative covers the solver's rounding.
TEST(TopologyUpdate, APieceCutFreeFallsWithoutASingularSolve) {
  for (const std::string solver : {"cholmod", "pcg-factor"}) {
    SCOPED_TRACE(solver);
    TetMesh mesh = small_box();
    FemSystemOptions options = soft_tissue(MassModel::lumped);
    options.damping = {};
    options.loads.nodal_forces.clear();
    LocallyUpdated sim(mesh, options, nodes_near_low_x(mesh, 0.0), solver);
    sim.step();
    cutting::SpatialGrid grid = cutting::SpatialGrid::over_mesh(mesh, mesh.rest_positions());
    const auto on_plane = [](double y, double z) { return Vec3(1.07 + 0.1 * y + 0.05 * z, y, z); };
    const cutting::SweptSurface blade = cutting::sweep(cutting::BladePose{{on_plane(-0.45, -0.5), on_plane(-0.45, 1.6)}},
                                                       cutting::BladePose{{on_plane(1.5, -0.5), on_plane(1.5, 1.6)}});
    const TopologyChange change = cutting::to_fem_change(cutting::cut_through(mesh, grid, blade), mesh);
    const TopologyUpdateReport report = sim.apply(change);
    EXPECT_TRUE(report.pattern_changed);
    const TetMesh::Components components = mesh.connected_components();
    ASSERT_EQ(components.count, 2);
    // The free piece: nodes of tets in the component without a fixed node.
    std::vector<char> in_free_piece(mesh.num_nodes(), 0);
    const int fixed_label = components.label_of_tet[static_cast<std::size_t>(mesh.tets_of_node(0).front())];
    mesh.for_each_tet([&](TetId tet, const TetNodes& nodes) {
      if (components.label_of_tet[static_cast<std::size_t>(tet)] != fixed_label)
        for (NodeId node : nodes) in_free_piece[static_cast<std::size_t>(node)] = 1;
    });
    const auto mean_velocity = [&]() {
      Vec3 momentum = Vec3::Zero();
      double mass = 0.0;
      for (std::size_t node = 0; node < mesh.num_nodes(); ++node) {
        if (!in_free_piece[node]) continue;
        const double m = sim.system().mass().lumped()(3 * static_cast<Eigen::Index>(node));
        momentum += m * sim.state().velocities.segment<3>(3 * static_cast<Eigen::Index>(node));
        mass += m;
      }
      return Vec3(momentum / mass);
    };
    for (int step = 0; step < 10; ++step) {
      const Vec3 before = mean_velocity();
      ASSERT_NO_THROW(sim.step()) << step;
      EXPECT_LE((mean_velocity() - before - kDt * kGravity).norm(), 1e-8 * kGravity.norm() * kDt) << step;
    }
  }
}

class RealMeshUpdate : public ::testing::TestWithParam<std::string> {};

TEST_P(RealMeshUpdate, ProgressiveCutMatchesARebuildAfterEveryStep) {
  SOFTCUT_EXTERNAL_FILE_OR_RETURN(path, GetParam());
  TetMesh mesh = scenes::read_mesh(path).mesh;
  // At the rest shape, as the cutter's own real-mesh tests cut (a blade placed on the rest
  // bounds can graze the deformed shape in configurations the cutter refuses).
  EXPECT_GE(cut_progressively_and_compare(mesh, 25, 0.0, false, "eigen-ldlt"), 2);
}

INSTANTIATE_TEST_SUITE_P(SharedData, RealMeshUpdate, ::testing::Values("sofa/liver.msh", "ipc/bar-2523.msh"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

// ---- Bad input and the constraint API ----

TEST(TopologyUpdate, AChangeThatBreaksItsContractIsRejectedWithItsProblem) {
  TetMesh mesh = small_box();
  FemSystem system(mesh, soft_tissue(MassModel::lumped));
  TopologyChange wrong_start;
  wrong_start.first_new_node = 3;
  try {
    system.apply_topology_change(wrong_start);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("starts at node 3"), std::string::npos) << error.what();
  }
  TopologyChange still_live;
  still_live.first_new_node = static_cast<NodeId>(mesh.num_nodes());
  still_live.removed_tets = {5};
  try {
    system.apply_topology_change(still_live);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("removed tet 5"), std::string::npos) << error.what();
  }
}

TEST(DirichletConstraints, ConstrainLikeCopiesTheConstraintOfItsModel) {
  TetMesh mesh = small_box();
  DirichletConstraints constraints;
  const std::vector<NodeId> fixed{4, 2};
  constraints.fix(mesh, fixed);
  const std::vector<NodeId> moving{7};
  constraints.prescribe(mesh, moving, [](const Vec3& rest, double time) { return Vec3(rest + time * Vec3::UnitX()); });
  const NodeId fresh = mesh.add_node(Vec3(0.5, 0.5, 0.5));
  const NodeId another = mesh.add_node(Vec3(0.25, 0.5, 0.5));
  constraints.grow_to(mesh.num_nodes());
  EXPECT_FALSE(constraints.is_constrained(fresh));
  constraints.constrain_like(mesh, fresh, 7);
  constraints.constrain_like(mesh, another, 4);
  EXPECT_EQ(constraints.constrained_nodes(), (std::vector<NodeId>{2, 4, 7, fresh, another}));
  // The copied motion acts on the node's own rest position.
  EXPECT_EQ(constraints.target_position(mesh, fresh, 2.0), Vec3(2.5, 0.5, 0.5));
  EXPECT_EQ(constraints.target_position(mesh, another, 2.0), Vec3(0.25, 0.5, 0.5));
  constraints.constrain_like(mesh, another, 0);  // node 0 is free
  EXPECT_FALSE(constraints.is_constrained(another));
  EXPECT_THROW(constraints.constrain_like(mesh, fresh + 5, 4), std::invalid_argument);
}

}  // namespace
}  // namespace softcut::fem
