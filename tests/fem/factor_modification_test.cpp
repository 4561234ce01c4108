// In-place modification of the CHOLMOD factors after a topology change (issue 4): the cholmod
// solver and pcg-factor's constant factor follow random conforming edits of a box mesh (edge
// bisections that add nodes, removed tet regions, moved nodes) by deleting and re-adding the
// changed rows, and the result equals a fresh factorisation; the counters prove that no full
// factorisation happened; large changes and an exhausted spare capacity fall back to one; a
// modification that makes the matrix indefinite is a LinearSolverError; the implicit integrators
// pass the changed rows on, and a solver that only knows the bool notification still works.

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "softcut/fem/edge_bisection.h"
#include "softcut/fem/fem_system.h"
#include "softcut/fem/integrator.h"
#include "softcut/fem/linear_solver.h"
#include "softcut/fem/mesh_generators.h"

namespace softcut::fem {
namespace {

constexpr double kDt = 1e-2;

// Relative residual the modified factors must reach, |b - A x| / |b| <= 1e-10. A backward stable
// Cholesky solve leaves a residual of about c n eps |A| |x|, i.e. |r| / |b| <~ c n eps cond(A);
// cond(M + h^2 K0) is about 1e3 here (h = 0.01 s, E = 2e4 Pa), so a fresh factor gives ~1e-13.
// Each rowdel / rowadd is a stable rank-one modification (Davis & Hager 2005); 1e-10 leaves three
// orders of magnitude for the rounding of up to a few hundred of them, and is still far below
// any error a wrong factor (a missed row, a pair entered twice) would give (>= 1e-4).
constexpr double kResidualTolerance = 1e-10;

FemSystemOptions tissue() {
  FemSystemOptions options;
  options.material = Material{.youngs_modulus = 2e4, .poisson_ratio = 0.4, .density = 1000.0};
  return options;
}

TetMesh test_box() {
  return make_box_mesh(BoxMeshSpec{.max_corner = Vec3(2.0, 1.0, 1.0), .cells = {8, 4, 4}});
}

// A = M + h^2 K0 of the system's current mesh (lumped M, K at the rest shape), with a unit
// diagonal for the dofs of nodes no tet uses (left by removed regions): SPD, the constant matrix
// pcg-factor keeps.
SparseMatrix rest_system_matrix(const FemSystem& system) {
  const StiffnessPattern& pattern = system.assembler().pattern();
  SparseMatrix stiffness = pattern.make_matrix(), matrix = pattern.make_matrix();
  ElasticForces forces;
  system.assembler().assemble_tangent(make_rest_state(system.mesh()).positions, StiffnessMode::warped, forces,
                                      stiffness);
  for (int e = 0; e < matrix.nonZeros(); ++e) matrix.valuePtr()[e] = kDt * kDt * stiffness.valuePtr()[e];
  for (int dof = 0; dof < pattern.num_dofs(); ++dof) {
    double& diagonal = matrix.valuePtr()[pattern.diagonal_entry(dof)];
    diagonal += system.mass().lumped()(dof);
    if (diagonal == 0.0) diagonal = 1.0;
  }
  return matrix;
}

Eigen::VectorXd test_rhs(Eigen::Index size) {
  Eigen::VectorXd b(size);
  for (Eigen::Index i = 0; i < size; ++i) b(i) = std::sin(0.37 * static_cast<double>(i)) + 0.1;
  return b;
}

double relative_residual(const SparseMatrix& a, const Eigen::VectorXd& b, const Eigen::VectorXd& x) {
  return (b - a * x).norm() / b.norm();
}

// Splits a random edge near `centre` at its middle (a conforming bisection: one new node).
TopologyChange bisect_edge_near(TetMesh& mesh, std::mt19937& rng, const Vec3& centre, double radius) {
  std::vector<TetId> nearby;
  mesh.for_each_tet([&](TetId tet, const TetNodes& nodes) {
    if ((mesh.rest_position(nodes[0]) - centre).norm() < radius) nearby.push_back(tet);
  });
  if (nearby.empty()) nearby = mesh.live_tets();
  const TetId tet = nearby[std::uniform_int_distribution<std::size_t>(0, nearby.size() - 1)(rng)];
  return bisect_edge(mesh, edge_key_of(mesh.tet(tet), std::uniform_int_distribution<int>(0, 5)(rng)), 0.5);
}

// Removes the live tets whose first node lies within `radius` of `centre`.
TopologyChange remove_region(TetMesh& mesh, const Vec3& centre, double radius) {
  TopologyChange change;
  change.first_new_node = static_cast<NodeId>(mesh.num_nodes());
  for (TetId tet : mesh.live_tets())
    if ((mesh.rest_position(mesh.tet(tet)[0]) - centre).norm() < radius) {
      mesh.remove_tet(tet);
      change.removed_tets.push_back(tet);
    }
  return change;
}

// A system with a solver whose factor follows the system's topology changes.
class FollowedSystem {
 public:
  // On this small box a full factorisation is cheaper than most modifications, so the cost
  // model is switched off (a huge ratio) unless a test sets `max_cost_ratio`.
  // `storage`: the solver is given the matrices in full or as their lower triangles.
  FollowedSystem(const std::string& solver, bool modify_in_place = true, double max_cost_ratio = 1e9,
                 SymmetricStorage storage = SymmetricStorage::full, TetMesh mesh = test_box())
      : mesh_(std::move(mesh)), system_(std::make_unique<FemSystem>(mesh_, tissue())), storage_(storage) {
    LinearSolverOptions options;
    options.relative_tolerance = 1e-12;
    options.modify_factor_in_place = modify_in_place;
    options.max_modification_cost_ratio = max_cost_ratio;
    solver_ = make_linear_solver(solver, options);
    matrix_ = rest_system_matrix(*system_);
    set_up();
  }

  // Applies `change` (already made on mesh()) and passes it to the solver with its rows, then
  // sets the solver up with the new matrix after `spoil` (if given) has edited it.
  LinearSystemChange apply(const TopologyChange& change,
                           const std::function<void(SparseMatrix&, const LinearSystemChange&)>& spoil = {}) {
    const std::uint64_t revision = system_->topology_revision();
    const TopologyUpdateReport report = system_->apply_topology_change(change);
    LinearSystemChange system_change;
    system_change.pattern_changed = report.pattern_changed;
    system_change.changed_rows = system_->dofs_changed_since(revision);
    system_change.num_rows = static_cast<int>(system_->num_dofs());
    solver_->notify_topology_change(system_change);
    matrix_ = rest_system_matrix(*system_);
    if (spoil) spoil(matrix_, system_change);
    set_up();
    return system_change;
  }

  TetMesh& mesh() { return mesh_; }
  const FemSystem& system() const { return *system_; }
  LinearSolver& solver() { return *solver_; }
  const SparseMatrix& matrix() const { return matrix_; }

 private:
  void set_up() {
    if (storage_ == SymmetricStorage::full) {
      solver_->setup(matrix_);
      return;
    }
    lower_triangle_ = SparseMatrix(matrix_.triangularView<Eigen::Lower>());
    solver_->setup_lower_triangle(lower_triangle_);
  }

  TetMesh mesh_;
  std::unique_ptr<FemSystem> system_;
  SymmetricStorage storage_;
  std::unique_ptr<LinearSolver> solver_;
  SparseMatrix matrix_;
  SparseMatrix lower_triangle_;  // of matrix_, what the solver was given if storage_ says so
};

// A sequence of small cuts near the middle of the box: bisections, a moved node, a small
// removed region.
TopologyChange random_small_edit(TetMesh& mesh, std::mt19937& rng, int index) {
  const Vec3 centre(1.0, 0.5, 0.5);
  if (index % 5 == 4) return remove_region(mesh, centre + Vec3(0.3 * (index % 3) - 0.3, 0.0, 0.2), 0.2);
  return bisect_edge_near(mesh, rng, centre, 0.3);
}

// Also with the matrices given as their lower triangles (SymmetricStorage::lower_triangle, as the
// linearised backward Euler step gives them): the modification then gathers each changed row's
// entries right of the diagonal from the later rows, with the same result.
TEST(FactorModification, CholmodFactorFollowsRandomCutsWithoutRefactorising) {
  for (const SymmetricStorage storage : {SymmetricStorage::full, SymmetricStorage::lower_triangle}) {
    SCOPED_TRACE(storage == SymmetricStorage::full ? "full storage" : "lower triangle");
    FollowedSystem followed("cholmod", true, 1e9, storage);
    std::mt19937 rng(4);
    for (int edit = 0; edit < 12; ++edit) {
      SCOPED_TRACE("edit " + std::to_string(edit));
      const LinearSystemChange change = followed.apply(random_small_edit(followed.mesh(), rng, edit));
      const Eigen::VectorXd b = test_rhs(followed.matrix().rows());
      Eigen::VectorXd x;
      const LinearSolveReport report = followed.solver().solve(b, x);
      EXPECT_LT(relative_residual(followed.matrix(), b, x), kResidualTolerance);
      EXPECT_NEAR(report.relative_residual, relative_residual(followed.matrix(), b, x), 1e-14);
      // Equal to a fresh factorisation: both solve the same system to rounding, so the solutions
      // differ by about cond(A) times the residuals (~1e-13).
      auto fresh = make_linear_solver("cholmod");
      fresh->setup(followed.matrix());
      Eigen::VectorXd x_fresh;
      fresh->solve(b, x_fresh);
      EXPECT_LT((x - x_fresh).norm(), kResidualTolerance * x_fresh.norm());
      EXPECT_FALSE(change.changed_rows.empty());
      EXPECT_LT(change.changed_rows.size(), followed.matrix().rows() / 10);
    }
    const LinearSolverCounters& counters = followed.solver().counters();
    EXPECT_EQ(counters.factor_modifications, 12);
    EXPECT_EQ(counters.full_refactorizations, 0);
    EXPECT_EQ(counters.numeric_factorizations, 1);  // the first setup only
    EXPECT_EQ(counters.symbolic_analyses, 1);       // new nodes went into spare rows
    EXPECT_GT(counters.rows_modified, 12 * 3);
  }
}

// A banded matrix's own order is kept at the first factorisation (the beam, numbered slice by
// slice), but on its elimination tree, a chain, the cost model refuses every in-place
// modification. So a factor asked to follow a topology change goes over to CHOLMOD's
// fill-reducing order at its next analysis, and later cuts can be modified in place again. The
// cost model is on, as by default (max_cost_ratio 1): on this small beam it modifies one of the
// four cuts and refactorises for the others; left on the band, it modifies none.
TEST(FactorModification, ABandedFactorGoesOverToAFillReducingOrderOnceItFollowsCuts) {
  for (const std::string solver : {"cholmod", "pcg-factor"}) {
    SCOPED_TRACE(solver);
    FollowedSystem followed(solver, true, 1.0, SymmetricStorage::lower_triangle, make_beam_mesh(4));
    EXPECT_EQ(followed.solver().counters().natural_orderings, 1);
    std::mt19937 rng(6);
    for (int cut = 0; cut < 4; ++cut) {
      SCOPED_TRACE("cut " + std::to_string(cut));
      followed.apply(bisect_edge_near(followed.mesh(), rng, Vec3(2.0 + 2.0 * cut, 0.5, 0.5), 0.3));
      const Eigen::VectorXd b = test_rhs(followed.matrix().rows());
      Eigen::VectorXd x;
      const LinearSolveReport report = followed.solver().solve(b, x);
      EXPECT_TRUE(report.converged);
      EXPECT_LT(relative_residual(followed.matrix(), b, x), kResidualTolerance);
    }
    const LinearSolverCounters& counters = followed.solver().counters();
    EXPECT_EQ(counters.natural_orderings, 1);  // the first analysis only
    EXPECT_GE(counters.factor_modifications, 1) << counters.full_refactorizations << " full refactorisations";
  }
}

// pcg-factor's constant matrix after the cuts is exactly the new rest matrix (its unchanged
// entries equal the new ones), so the modified factor is an exact inverse: PCG converges in one
// iteration (two when rounding leaves the first residual just above 1e-12).
TEST(FactorModification, PcgConstantFactorFollowsRandomCutsWithoutRefactorising) {
  for (const SymmetricStorage storage : {SymmetricStorage::full, SymmetricStorage::lower_triangle}) {
    SCOPED_TRACE(storage == SymmetricStorage::full ? "full storage" : "lower triangle");
    FollowedSystem followed("pcg-factor", true, 1e9, storage);
    std::mt19937 rng(5);
    for (int edit = 0; edit < 12; ++edit) {
      SCOPED_TRACE("edit " + std::to_string(edit));
      followed.apply(random_small_edit(followed.mesh(), rng, edit));
      const Eigen::VectorXd b = test_rhs(followed.matrix().rows());
      Eigen::VectorXd x;
      const LinearSolveReport report = followed.solver().solve(b, x);
      EXPECT_TRUE(report.converged);
      EXPECT_LE(report.iterations, 2);
      EXPECT_LT(relative_residual(followed.matrix(), b, x), kResidualTolerance);
    }
    const LinearSolverCounters& counters = followed.solver().counters();
    EXPECT_EQ(counters.factor_modifications, 12);
    EXPECT_EQ(counters.full_refactorizations, 0);
    EXPECT_EQ(counters.numeric_factorizations, 1);
  }
}

// The same cuts with in-place modification switched off: every change is a full factorisation,
// and the solutions agree with the modified factor's.
TEST(FactorModification, SwitchedOffEveryChangeIsAFullFactorisationWithTheSameSolution) {
  FollowedSystem modified("cholmod"), refactorised("cholmod", /*modify_in_place=*/false);
  std::mt19937 rng_a(6), rng_b(6);
  for (int edit = 0; edit < 6; ++edit) {
    modified.apply(random_small_edit(modified.mesh(), rng_a, edit));
    refactorised.apply(random_small_edit(refactorised.mesh(), rng_b, edit));
    const Eigen::VectorXd b = test_rhs(modified.matrix().rows());
    Eigen::VectorXd x_modified, x_refactorised;
    modified.solver().solve(b, x_modified);
    refactorised.solver().solve(b, x_refactorised);
    EXPECT_LT((x_modified - x_refactorised).norm(), kResidualTolerance * x_refactorised.norm());
  }
  EXPECT_EQ(modified.solver().counters().factor_modifications, 6);
  EXPECT_EQ(refactorised.solver().counters().factor_modifications, 0);
  EXPECT_EQ(refactorised.solver().counters().full_refactorizations, 6);
}

// The cost model decides: with a ratio of 0 no modification is cheap enough, with a huge one
// every change small enough is modified.
TEST(FactorModification, TheCostRatioChoosesBetweenModificationAndRefactorisation) {
  for (const std::string solver : {"cholmod", "pcg-factor"}) {
    SCOPED_TRACE(solver);
    FollowedSystem never(solver, true, 0.0), always(solver, true, 1e9);
    std::mt19937 rng_a(11), rng_b(11);
    for (int edit = 0; edit < 4; ++edit) {
      never.apply(bisect_edge_near(never.mesh(), rng_a, Vec3(1.0, 0.5, 0.5), 0.3));
      always.apply(bisect_edge_near(always.mesh(), rng_b, Vec3(1.0, 0.5, 0.5), 0.3));
    }
    EXPECT_EQ(never.solver().counters().full_refactorizations, 4);
    EXPECT_EQ(never.solver().counters().factor_modifications, 0);
    EXPECT_EQ(always.solver().counters().full_refactorizations, 0);
    EXPECT_EQ(always.solver().counters().factor_modifications, 4);
  }
}

// Fallbacks: a change of more than 10% of the rows, and new rows beyond the spare capacity
// (max(192, 5%) rows, i.e. 64 new nodes here), are full factorisations, after which the spare
// rows are there again and modifications resume; the bool notification (rows unknown) is one
// too. The solves stay exact throughout.
TEST(FactorModification, FallsBackToAFullFactorisationWhenTheChangeIsLargeOrTheCapacityIsExhausted) {
  for (const std::string solver : {"cholmod", "pcg-factor"}) {
    SCOPED_TRACE(solver);
    FollowedSystem followed(solver);
    const auto check_solve = [&] {
      const Eigen::VectorXd b = test_rhs(followed.matrix().rows());
      Eigen::VectorXd x;
      followed.solver().solve(b, x);
      EXPECT_LT(relative_residual(followed.matrix(), b, x), kResidualTolerance);
    };
    // A large removed region: more than 10% of the rows change.
    const LinearSystemChange large = followed.apply(remove_region(followed.mesh(), Vec3(1.0, 0.5, 0.5), 0.45));
    ASSERT_GT(large.changed_rows.size(), followed.matrix().rows() / 10);
    EXPECT_EQ(followed.solver().counters().full_refactorizations, 1);
    EXPECT_EQ(followed.solver().counters().factor_modifications, 0);
    check_solve();

    // Many small bisections, one by one: each is a modification until the 64 spare nodes are
    // used up; the one that needs more is a full factorisation (which makes new spare rows).
    std::mt19937 rng(8);
    for (int edit = 0; edit < 80; ++edit) {
      followed.apply(bisect_edge_near(followed.mesh(), rng, Vec3(0.3 + 0.018 * edit, 0.5, 0.5), 0.25));
      check_solve();
    }
    // 64 fit in the spare rows; the fill limit (1.5x) may add a fallback of its own.
    EXPECT_GE(followed.solver().counters().full_refactorizations, 2);
    EXPECT_GE(followed.solver().counters().factor_modifications, 64);
    EXPECT_EQ(followed.solver().counters().full_refactorizations + followed.solver().counters().factor_modifications, 81);

    // Rows unknown: a full factorisation.
    const int full_before = followed.solver().counters().full_refactorizations;
    followed.solver().notify_topology_change(false);
    followed.solver().setup(followed.matrix());
    EXPECT_EQ(followed.solver().counters().full_refactorizations, full_before + 1);
    check_solve();
  }
}

// A modification that makes the matrix indefinite (a changed row whose diagonal is negated) is a
// LinearSolverError saying "not positive definite", never a factor with a negative pivot; the
// next full setup works again.
TEST(FactorModification, AModificationThatIsNotPositiveDefiniteIsALinearSolverError) {
  for (const std::string solver : {"cholmod", "pcg-factor"}) {
    SCOPED_TRACE(solver);
    FollowedSystem followed(solver);
    std::mt19937 rng(9);
    const auto negate_a_changed_diagonal = [](SparseMatrix& matrix, const LinearSystemChange& change) {
      const int row = change.changed_rows[change.changed_rows.size() / 2];
      matrix.coeffRef(row, row) = -matrix.coeff(row, row);
    };
    try {
      followed.apply(bisect_edge_near(followed.mesh(), rng, Vec3(1.0, 0.5, 0.5), 0.3), negate_a_changed_diagonal);
      Eigen::VectorXd x;
      followed.solver().solve(test_rhs(followed.matrix().rows()), x);
      FAIL() << "expected LinearSolverError";
    } catch (const LinearSolverError& error) {
      EXPECT_NE(std::string(error.what()).find("not positive definite"), std::string::npos) << error.what();
      EXPECT_NE(std::string(error.what()).find(solver), std::string::npos) << error.what();
    }
    // Set up again with the good matrix: a full factorisation, exact.
    const SparseMatrix good = rest_system_matrix(followed.system());
    followed.solver().setup(good);
    const Eigen::VectorXd b = test_rhs(good.rows());
    Eigen::VectorXd x;
    followed.solver().solve(b, x);
    EXPECT_LT(relative_residual(good, b, x), kResidualTolerance);
  }
}

// A solver as a user would write it: it overrides only the bool notification.
class BoolOnlySolver final : public LinearSolver {
 public:
  std::string_view name() const override { return "bool-only"; }
  void setup(const SparseMatrix& matrix) override { inner_->setup(matrix); }
  LinearSolveReport solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) override {
    return inner_->solve(rhs, solution);
  }
  void notify_topology_change(bool pattern_changed) override {
    LinearSolver::notify_topology_change(pattern_changed);
    inner_->notify_topology_change(pattern_changed);
  }

 private:
  std::unique_ptr<LinearSolver> inner_ = make_linear_solver("eigen-ldlt");
};

// A solver that records the changes the integrators pass on.
class RecordingSolver final : public LinearSolver {
 public:
  static inline std::vector<LinearSystemChange> received;
  std::string_view name() const override { return "recording"; }
  void setup(const SparseMatrix& matrix) override { inner_->setup(matrix); }
  LinearSolveReport solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) override {
    return inner_->solve(rhs, solution);
  }
  void notify_topology_change(const LinearSystemChange& change) override {
    LinearSolver::notify_topology_change(change);
    received.push_back(change);
    inner_->notify_topology_change(change);
  }

 private:
  std::unique_ptr<LinearSolver> inner_ = make_linear_solver("cholmod");
};

// Runs two steps, a bisection, two more steps, with `solver`; returns the last state.
FemState run_with_a_cut(const std::string& integrator_name, const std::string& solver, TetMesh& mesh,
                        std::vector<int>* expected_rows = nullptr) {
  FemSystemOptions options = tissue();
  options.loads.gravity = Vec3(0.0, 0.0, -9.81);
  FemSystem system(mesh, options);
  system.constraints().fix(mesh, nodes_in_box(mesh, Vec3(-1, -1, -1), Vec3(1e-9, 2, 2)));
  IntegratorOptions integrator_options;
  integrator_options.linear_solver = solver;
  integrator_options.linear_solver_options.relative_tolerance = 1e-12;
  auto integrator = make_integrator(integrator_name, integrator_options);
  FemState state = make_rest_state(mesh);
  integrator->step(system, state, kDt);
  integrator->step(system, state, kDt);
  std::mt19937 rng(10);
  const TopologyChange change = bisect_edge_near(mesh, rng, Vec3(1.0, 0.5, 0.5), 0.3);
  const std::uint64_t revision = system.topology_revision();
  const TopologyUpdateReport report = system.apply_topology_change(change);
  if (expected_rows != nullptr) *expected_rows = system.dofs_changed_since(revision);
  carry_node_vector(change, state.positions);
  carry_node_vector(change, state.velocities);
  integrator->notify_topology_change(report.pattern_changed);
  integrator->step(system, state, kDt);
  integrator->step(system, state, kDt);
  return state;
}

// The implicit integrators pass the rows of the touched nodes on (with the new size), a solver
// that knows only the bool notification gets that one and gives the same motion, and pcg-factor
// in a running simulation modifies its constant factor instead of refactorising it.
TEST(FactorModification, IntegratorsPassTheChangedRowsAndBoolOnlySolversStillWork) {
  register_linear_solver("recording", [](const LinearSolverOptions&) { return std::make_unique<RecordingSolver>(); });
  register_linear_solver("bool-only", [](const LinearSolverOptions&) { return std::make_unique<BoolOnlySolver>(); });
  for (const std::string integrator : {"backward-euler", "backward-euler-newton", "sundials-arkode"}) {
    SCOPED_TRACE(integrator);
    RecordingSolver::received.clear();
    TetMesh recorded_mesh = test_box(), bool_only_mesh = test_box();
    std::vector<int> expected_rows;
    const FemState recorded = run_with_a_cut(integrator, "recording", recorded_mesh, &expected_rows);
    ASSERT_EQ(RecordingSolver::received.size(), 1u);
    const LinearSystemChange& change = RecordingSolver::received.front();
    EXPECT_FALSE(change.all_rows_changed);
    EXPECT_TRUE(change.pattern_changed);
    EXPECT_EQ(change.num_rows, static_cast<int>(3 * recorded_mesh.num_nodes()));
    EXPECT_EQ(change.changed_rows, expected_rows);
    EXPECT_TRUE(std::binary_search(change.changed_rows.begin(), change.changed_rows.end(), change.num_rows - 1));

    const FemState bool_only = run_with_a_cut(integrator, "bool-only", bool_only_mesh);
    // Two direct solvers on the same matrices: equal to rounding (cond ~1e3, so 1e-9 is loose).
    EXPECT_LT((bool_only.positions - recorded.positions).norm(), 1e-9 * recorded.positions.norm());
  }
}

TEST(FactorModification, PcgFactorInASimulationModifiesItsConstantFactorAtACut) {
  TetMesh mesh = test_box(), reference_mesh = test_box();
  // Count through a registered wrapper that keeps the counters of its pcg-factor solver.
  static LinearSolverCounters pcg_factor_counters;
  static int lower_triangle_setups = 0;
  class CountedPcgFactor final : public LinearSolver {
   public:
    ~CountedPcgFactor() override { pcg_factor_counters = inner_->counters(); }
    std::string_view name() const override { return "counted-pcg-factor"; }
    // The step gives pcg-factor the lower triangle: so does it through this wrapper.
    bool accepts(SymmetricStorage storage) const override { return inner_->accepts(storage); }
    void setup(const SparseMatrix& matrix) override { inner_->setup(matrix); }
    void setup_lower_triangle(const SparseMatrix& lower) override {
      ++lower_triangle_setups;
      inner_->setup_lower_triangle(lower);
    }
    LinearSolveReport solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) override {
      return inner_->solve(rhs, solution);
    }
    void notify_topology_change(const LinearSystemChange& change) override { inner_->notify_topology_change(change); }

   private:
    std::unique_ptr<LinearSolver> inner_ = make_linear_solver(
        "pcg-factor", LinearSolverOptions{.relative_tolerance = 1e-12, .max_modification_cost_ratio = 1e9});
  };
  register_linear_solver("counted-pcg-factor", [](const LinearSolverOptions&) { return std::make_unique<CountedPcgFactor>(); });
  const FemState with_pcg = run_with_a_cut("backward-euler", "counted-pcg-factor", mesh);
  EXPECT_EQ(pcg_factor_counters.factor_modifications, 1);
  EXPECT_EQ(pcg_factor_counters.numeric_factorizations, 1);
  EXPECT_EQ(pcg_factor_counters.full_refactorizations, 0);
  EXPECT_EQ(pcg_factor_counters.solves, 4);
  EXPECT_EQ(lower_triangle_setups, 4);
  // The motion equals the direct solver's to the PCG tolerance (1e-12 relative residual; the
  // positions differ by far less than 1e-9 of their size).
  const FemState with_cholmod = run_with_a_cut("backward-euler", "cholmod", reference_mesh);
  EXPECT_LT((with_pcg.positions - with_cholmod.positions).norm(), 1e-9 * with_cholmod.positions.norm());
}

}  // namespace
}  // namespace softcut::fem
