// Simulation: stepping with probes and metrics, failure that restores the last good state, and
// the reaction to a mesh edit. A conforming edge bisection that places the new node on the
// current (piecewise linear) deformation changes neither the elastic energy nor the
// gravitational potential, so both must be equal before and after the edit.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "softcut/coupling/rebuild_verification.h"
#include "softcut/coupling/simulation.h"
#include "softcut/cutting/cutter_variant.h"
#include "softcut/fem/dirichlet_constraints.h"
#include "softcut/fem/edge_bisection.h"
#include "softcut/fem/mesh_generators.h"

namespace softcut::coupling {
namespace {

SimulationSetup beam_setup(const fem::TetMesh& mesh) {
  SimulationSetup setup;
  setup.system.material = fem::Material{.youngs_modulus = 5e6, .poisson_ratio = 0.3, .density = 1000};
  setup.system.loads.gravity = fem::Vec3(0, 0, -9.81);
  setup.constraints.push_back(
      ConstraintSet{fem::nodes_in_half_space(mesh, fem::Vec3(1e-9, 0, 0), fem::Vec3(1, 0, 0)), std::nullopt});
  setup.integrator = "backward-euler";
  setup.dt = 0.01;
  setup.probe_energy = true;
  setup.probe_quality = true;
  return setup;
}

fem::TopologyChange bisect_edge(fem::TetMesh& mesh, fem::NodeId a, fem::NodeId b, double t) {
  return fem::bisect_edge(mesh, fem::make_edge_key(a, b), t);
}

// The node of make_beam_mesh(1) at grid point (i, j, k) of its 11 x 2 x 2 grid (unit spacing),
// found by position so that the tests do not depend on the generator's numbering.
fem::NodeId beam_node(const fem::TetMesh& mesh, int i, int j, int k) {
  const fem::Vec3 point(i, j, k);
  for (std::size_t node = 0; node < mesh.num_nodes(); ++node)
    if (mesh.rest_position(static_cast<fem::NodeId>(node)) == point) return static_cast<fem::NodeId>(node);
  throw std::logic_error("beam_node: no node at the grid point");
}

TEST(Simulation, StepsMeasureAndSag) {
  fem::TetMesh mesh = fem::make_beam_mesh(1);
  Simulation simulation(std::move(mesh), beam_setup(fem::make_beam_mesh(1)));
  const StepMetrics initial = simulation.initial_metrics();
  EXPECT_EQ(initial.step, 0);
  EXPECT_EQ(initial.tets, 60u);
  EXPECT_DOUBLE_EQ(initial.elastic_energy, 0.0);
  StepMetrics last;
  for (int i = 0; i < 5; ++i) last = simulation.step();
  EXPECT_EQ(last.step, 5);
  EXPECT_NEAR(last.time, 0.05, 1e-12);
  EXPECT_GT(last.elastic_energy, 0.0);
  EXPECT_LT(last.potential_energy, initial.potential_energy) << "gravity pulled the beam down";
  EXPECT_GT(last.qar, 0.0);
  EXPECT_TRUE(std::isnan(last.condition_estimate)) << "condition was not asked for";
  EXPECT_EQ(last.values().size(), StepMetrics::columns().size());
  // The clamped end stays put.
  EXPECT_EQ(simulation.positions()[0], fem::Vec3(0, 0, 0));
}

TEST(Simulation, EdgeBisectionKeepsTheDeformationEnergyAndGrowsTheFixedSet) {
  const fem::TetMesh reference_mesh = fem::make_beam_mesh(1);
  Simulation simulation(fem::make_beam_mesh(1), beam_setup(reference_mesh));
  for (int i = 0; i < 10; ++i) simulation.step();
  const fem::SystemEnergies before = simulation.system().energies(simulation.state());

  // An interior edge in the deformed middle of the beam, and an edge on the clamped face.
  const fem::NodeId a = beam_node(reference_mesh, 5, 0, 0), b = beam_node(reference_mesh, 6, 0, 0);
  const auto report = simulation.apply_topology_change([&](fem::TetMesh& m) { return bisect_edge(m, a, b, 0.3); });
  EXPECT_EQ(report.new_nodes, 1u);
  EXPECT_EQ(report.tets_added, 2 * report.tets_removed);
  EXPECT_TRUE(simulation.mesh().validate().empty());
  const fem::SystemEnergies after = simulation.system().energies(simulation.state());
  // F is unchanged in every child tet, and the lumped first moment of mass is exact for a
  // linear field: both energies agree to rounding (1e-12 relative).
  EXPECT_NEAR(after.elastic, before.elastic, 1e-12 * std::abs(before.elastic));
  EXPECT_NEAR(after.gravitational, before.gravitational, 1e-12 * std::abs(before.gravitational));
  const fem::Vec3 expected = 0.7 * simulation.positions()[static_cast<std::size_t>(a)] +
                             0.3 * simulation.positions()[static_cast<std::size_t>(b)];
  EXPECT_TRUE(simulation.positions().back().isApprox(expected, 1e-14));

  // Nodes (0,0,0) and (0,1,0) are both clamped: the node splitting their edge is clamped too.
  const auto clamped = simulation.apply_topology_change([&](fem::TetMesh& m) {
    return bisect_edge(m, beam_node(reference_mesh, 0, 0, 0), beam_node(reference_mesh, 0, 1, 0), 0.5);
  });
  EXPECT_EQ(clamped.new_nodes, 1u);
  const fem::NodeId new_node = static_cast<fem::NodeId>(simulation.mesh().num_nodes() - 1);
  EXPECT_TRUE(simulation.system().constraints().is_constrained(new_node));
  for (int i = 0; i < 3; ++i) simulation.step();
  EXPECT_EQ(simulation.positions()[static_cast<std::size_t>(new_node)], simulation.mesh().rest_position(new_node));
}

TEST(Simulation, ABrokenChangeIsRefusedWithItsProblem) {
  const fem::TetMesh reference_mesh = fem::make_beam_mesh(1);
  Simulation simulation(fem::make_beam_mesh(1), beam_setup(reference_mesh));
  try {
    simulation.apply_topology_change([](fem::TetMesh& m) {
      fem::TopologyChange change;
      change.first_new_node = static_cast<fem::NodeId>(m.num_nodes());
      change.removed_tets.push_back(3);  // claimed removed, still live
      return change;
    });
    ADD_FAILURE() << "no error";
  } catch (const std::logic_error& error) {
    EXPECT_NE(std::string(error.what()).find("removed tet 3 is still live"), std::string::npos) << error.what();
  }
}

TEST(Simulation, AFailedStepRestoresTheLastGoodState) {
  const fem::TetMesh reference_mesh = fem::make_beam_mesh(1);
  SimulationSetup setup = beam_setup(reference_mesh);
  setup.integrator = "symplectic-euler";
  setup.dt = 0.05;  // far above the explicit critical step of this beam
  Simulation simulation(fem::make_beam_mesh(1), setup);
  long long good_steps = 0;
  bool failed = false;
  for (int i = 0; i < 2000 && !failed; ++i) {
    try {
      simulation.step();
      good_steps = simulation.steps_taken();
    } catch (const std::exception&) {
      failed = true;
    }
  }
  ASSERT_TRUE(failed) << "an explicit step 100x too large did not diverge";
  EXPECT_EQ(simulation.steps_taken(), good_steps);
  EXPECT_TRUE(simulation.state().positions.allFinite());
  EXPECT_TRUE(simulation.state().velocities.allFinite());
}

// The beam clamped at x = 0 is cut through at x = 5 by a blade that descends through it: the
// mesh stays valid with its volume, splits into two pieces, and the free piece falls while the
// clamped one stays up.
TEST(Simulation, ACutThroughTheBeamFreesAPieceThatFalls) {
  const fem::TetMesh reference_mesh = fem::make_beam_mesh(1);
  SimulationSetup setup = beam_setup(reference_mesh);
  setup.system.material.youngs_modulus = 5e8;  // stiff: the clamped half barely sags
  CutterSetup cutter;
  cutter.variant = "progressive-ss-shortcut";
  cutter.blade_edge = {fem::Vec3(5.03, -0.5, 0), fem::Vec3(5.03, 1.5, 0)};
  cutter.keyframes = {BladeKeyframe{0.0, fem::Vec3(0, 0, 1.5), Eigen::Quaterniond::Identity()},
                      BladeKeyframe{0.1, fem::Vec3(0, 0, -0.5), Eigen::Quaterniond::Identity()}};
  setup.cutter = cutter;
  Simulation simulation(fem::make_beam_mesh(1), setup);
  const double volume = simulation.mesh().total_volume();
  double added = 0;
  for (int i = 0; i < 30; ++i) {
    const StepMetrics m = simulation.step();
    added += m.tets_added;
    const auto violations = simulation.mesh().validate();
    ASSERT_TRUE(violations.empty()) << "step " << i << ": " << violations.front().message;
  }
  EXPECT_GT(added, 0);
  // Cutting conserves volume: sub-tets fill their parents exactly (rounding only).
  EXPECT_NEAR(simulation.mesh().total_volume(), volume, 1e-12 * volume);
  const fem::TetMesh::Components pieces = simulation.mesh().connected_components();
  ASSERT_EQ(pieces.count, 2);
  // Mean height of each piece's nodes: the free piece (beyond the cut) fell under gravity.
  double z_sum[2] = {0, 0}, x_sum[2] = {0, 0};
  int n[2] = {0, 0};
  const std::vector<fem::Vec3> x = simulation.positions();
  simulation.mesh().for_each_tet([&](fem::TetId tet, const fem::TetNodes& nodes) {
    const int piece = pieces.label_of_tet[static_cast<std::size_t>(tet)];
    for (fem::NodeId node : nodes) {
      z_sum[piece] += x[static_cast<std::size_t>(node)].z() - simulation.mesh().rest_position(node).z();
      x_sum[piece] += simulation.mesh().rest_position(node).x();
      ++n[piece];
    }
  });
  const int free_piece = x_sum[0] / n[0] > x_sum[1] / n[1] ? 0 : 1;
  const double free_drop = -z_sum[free_piece] / n[free_piece];
  const double clamped_drop = -z_sum[1 - free_piece] / n[1 - free_piece];
  // After 0.3 s of free fall a body drops g t^2 / 2 = 0.44 m; the clamped stiff half barely moves.
  EXPECT_GT(free_drop, 0.2);
  EXPECT_LT(clamped_drop, 0.05);
}

// The local FEM update and the rebuild from scratch follow the same trajectory through a cut:
// same mesh edits, same state to the direct solver's rounding.
TEST(Simulation, LocalUpdateFollowsTheRebuildThroughACut) {
  const fem::TetMesh reference_mesh = fem::make_beam_mesh(1);
  SimulationSetup setup = beam_setup(reference_mesh);
  setup.system.material.youngs_modulus = 5e7;
  CutterSetup cutter;
  cutter.variant = "progressive-ss";
  cutter.blade_edge = {fem::Vec3(5.03, -0.5, 0), fem::Vec3(5.03, 1.5, 0)};
  cutter.keyframes = {BladeKeyframe{0.0, fem::Vec3(0, 0, 1.37), Eigen::Quaterniond::Identity()},
                      BladeKeyframe{0.2, fem::Vec3(0, 0, -0.41), Eigen::Quaterniond::Identity()}};
  setup.cutter = cutter;
  SimulationSetup rebuild_setup = setup;
  rebuild_setup.fem_update = FemUpdate::rebuild;
  Simulation local(fem::make_beam_mesh(1), setup);
  Simulation rebuilt(fem::make_beam_mesh(1), rebuild_setup);
  int rebuilds = 0;
  for (int i = 0; i < 25; ++i) {
    const StepMetrics a = local.step();
    const StepMetrics b = rebuilt.step();
    ASSERT_EQ(a.tets, b.tets) << "step " << i;
    ASSERT_EQ(a.nodes, b.nodes) << "step " << i;
    // The rebuild's time is reported on the rebuilding path only; neither path verifies.
    EXPECT_TRUE(std::isnan(a.rebuild_ms)) << "step " << i;
    if (!std::isnan(b.rebuild_ms)) {
      ++rebuilds;
      EXPECT_GT(b.rebuild_ms, 0.0) << "step " << i;
    }
    EXPECT_TRUE(std::isnan(a.verify_max_rel_diff) && std::isnan(b.verify_max_rel_diff)) << "step " << i;
  }
  EXPECT_GT(rebuilds, 0);
  ASSERT_GT(local.mesh().num_tets(), 60u) << "the blade cut nothing";
  // Both solve the same systems with CHOLMOD; assembly order may differ by the rows' layout, so
  // states agree to rounding amplified by 25 steps: 1e-9 relative to the largest displacement.
  const Eigen::VectorXd ua = local.state().positions, ub = rebuilt.state().positions;
  double scale = 0;
  for (std::size_t n = 0; n < local.mesh().num_nodes(); ++n)
    scale = std::max(scale, (ua.segment<3>(3 * static_cast<Eigen::Index>(n)) -
                             local.mesh().rest_position(static_cast<fem::NodeId>(n))).norm());
  EXPECT_LT((ua - ub).cwiseAbs().maxCoeff(), 1e-9 * scale);
  EXPECT_LT((local.state().velocities - rebuilt.state().velocities).cwiseAbs().maxCoeff(),
            1e-9 * (1.0 + rebuilt.state().velocities.cwiseAbs().maxCoeff()));
}

TEST(Simulation, UnknownCutterVariantsAreRefused) {
  const fem::TetMesh reference_mesh = fem::make_beam_mesh(1);
  SimulationSetup setup = beam_setup(reference_mesh);
  CutterSetup cutter;
  cutter.variant = "scalpel";
  cutter.blade_edge = {fem::Vec3(5, -1, 0), fem::Vec3(5, 2, 0)};
  cutter.keyframes = {BladeKeyframe{0.0, fem::Vec3(0, 0, 2), Eigen::Quaterniond::Identity()},
                      BladeKeyframe{1.0, fem::Vec3(0, 0, -1), Eigen::Quaterniond::Identity()}};
  setup.cutter = cutter;
  try {
    Simulation simulation(fem::make_beam_mesh(1), setup);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("'scalpel' is not available"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("nearest-node"), std::string::npos) << error.what();
  }
}

// A snap threshold reaches the cutter for the variants that snap, and is refused, naming them,
// for the others (whichever they are today: the cutter says, Cutter::snaps).
TEST(Simulation, SnappingIsPassedOnOnlyForVariantsThatSnap) {
  const fem::TetMesh reference_mesh = fem::make_beam_mesh(1);
  SimulationSetup setup = beam_setup(reference_mesh);
  CutterSetup cutter;
  cutter.blade_edge = {fem::Vec3(5.03, -0.5, 0), fem::Vec3(5.03, 1.5, 0)};
  cutter.keyframes = {BladeKeyframe{0.0, fem::Vec3(0, 0, 1.37), Eigen::Quaterniond::Identity()},
                      BladeKeyframe{0.2, fem::Vec3(0, 0, -0.41), Eigen::Quaterniond::Identity()}};
  cutter.snap_threshold = 0.2;
  setup.cutter = cutter;
  int snapping = 0, refused = 0;
  for (const std::string& variant : cutter_variants()) {
    SCOPED_TRACE(variant);
    setup.cutter->variant = variant;
    if (cutting::Cutter::snaps(cutting::parse_cutter_variant(variant))) {
      ++snapping;
      EXPECT_NO_THROW(Simulation(fem::make_beam_mesh(1), setup));
      continue;
    }
    ++refused;
    try {
      Simulation simulation(fem::make_beam_mesh(1), setup);
      ADD_FAILURE() << "no error";
    } catch (const std::invalid_argument& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find("not available yet for the '" + variant + "' variant"), std::string::npos) << message;
      EXPECT_NE(message.find("snapping variants: " + snapping_variant_names()), std::string::npos) << message;
    }
  }
  EXPECT_GT(snapping, 0) << "mes snaps";
  EXPECT_GT(refused, 0) << "element deletion has nothing to snap";
}

// ---- Verification mode (FemUpdate::verify) ----

SimulationSetup beam_cut_setup(FemUpdate update) {
  const fem::TetMesh reference_mesh = fem::make_beam_mesh(1);
  SimulationSetup setup = beam_setup(reference_mesh);
  setup.system.material.youngs_modulus = 5e7;
  CutterSetup cutter;
  cutter.variant = "progressive-ss-shortcut";
  cutter.blade_edge = {fem::Vec3(5.03, -0.5, 0), fem::Vec3(5.03, 1.5, 0)};
  cutter.keyframes = {BladeKeyframe{0.0, fem::Vec3(0, 0, 1.37), Eigen::Quaterniond::Identity()},
                      BladeKeyframe{0.2, fem::Vec3(0, 0, -0.41), Eigen::Quaterniond::Identity()}};
  setup.cutter = cutter;
  setup.fem_update = update;
  return setup;
}

// Every cutting step is checked against a rebuild and reports it; steps without a cut report
// nothing; and checking does not change the local path: the run equals a plain local one
// bitwise (the rebuilt system is stepped on a copy of the state).
TEST(SimulationVerify, EveryCutIsComparedWithARebuildAndReported) {
  Simulation verified(fem::make_beam_mesh(1), beam_cut_setup(FemUpdate::verify));
  Simulation local(fem::make_beam_mesh(1), beam_cut_setup(FemUpdate::local));
  int verified_steps = 0;
  for (int i = 0; i < 25; ++i) {
    StepMetrics m;
    ASSERT_NO_THROW(m = verified.step()) << "step " << i + 1;
    local.step();
    // A step edited the mesh when the FEM recomputed rest data or patched rows for it.
    const bool edited = m.tets_recomputed > 0 || m.rows_patched > 0;
    if (!edited) {
      EXPECT_TRUE(std::isnan(m.rebuild_ms) && std::isnan(m.verify_max_rel_diff) &&
                  std::isnan(m.verify_solution_rel_diff))
          << "step " << m.step << " edited nothing but reports a verification";
      continue;
    }
    ++verified_steps;
    EXPECT_GT(m.rebuild_ms, 0.0) << m.step;
    EXPECT_GT(m.rebuild_solve_ms, 0.0) << m.step;
    EXPECT_GE(m.update_ms, 0.0) << m.step;
    // The limits the simulation enforces (it would have thrown): 1e-12 for matrices and
    // right-hand side, 1e-9 of the step's change for CHOLMOD's solution.
    EXPECT_LE(m.verify_max_rel_diff, 1e-12) << m.step;
    EXPECT_LE(m.verify_solution_rel_diff, 1e-9) << m.step;
  }
  EXPECT_GE(verified_steps, 3) << "the blade crossed the beam over several steps";
  EXPECT_EQ(verified.mesh().num_tets(), local.mesh().num_tets());
  EXPECT_EQ(verified.state().positions, local.state().positions);
  EXPECT_EQ(verified.state().velocities, local.state().velocities);
  // The columns exist by these names (the CSV header).
  const std::vector<std::string>& columns = StepMetrics::columns();
  for (const char* name : {"rebuild_ms", "rebuild_solve_ms", "verify_max_rel_diff", "verify_solution_rel_diff"})
    EXPECT_NE(std::find(columns.begin(), columns.end(), name), columns.end()) << name;
}

// A local update that misses part of an edit is caught. The edit below bisects an edge (which it
// declares) and also moves a far node's rest position (which it hides), so the local update keeps
// stale rest data there while the rebuild sees the moved node.
TEST(SimulationVerify, AnEditTheLocalUpdateMissesIsAMismatchNamingTheQuantity) {
  const fem::TetMesh reference_mesh = fem::make_beam_mesh(1);
  SimulationSetup setup = beam_setup(reference_mesh);
  setup.fem_update = FemUpdate::verify;
  Simulation simulation(fem::make_beam_mesh(1), setup);
  for (int i = 0; i < 3; ++i) simulation.step();
  // A declared edit alone passes.
  const auto honest = simulation.apply_topology_change([&](fem::TetMesh& m) {
    return bisect_edge(m, beam_node(reference_mesh, 5, 0, 0), beam_node(reference_mesh, 6, 0, 0), 0.5);
  });
  EXPECT_LE(honest.verify_max_rel_diff, 1e-12);
  EXPECT_GT(honest.rebuild_ms, 0.0);
  ASSERT_NO_THROW(simulation.step());
  try {
    simulation.apply_topology_change([&](fem::TetMesh& m) {
      const fem::NodeId far = beam_node(reference_mesh, 9, 1, 0);  // far from the bisected edge below
      m.set_rest_position(far, m.rest_position(far) + fem::Vec3(0.01, 0, 0));
      return bisect_edge(m, beam_node(reference_mesh, 3, 0, 0), beam_node(reference_mesh, 4, 0, 0), 0.5);
    });
    ADD_FAILURE() << "the hidden move was not noticed";
  } catch (const FemUpdateMismatch& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("before step 5"), std::string::npos) << message;
    EXPECT_NE(message.find("differs from a rebuild from scratch by"), std::string::npos) << message;
    EXPECT_NE(message.find("limit 1.00e-12"), std::string::npos) << message;
    // A moved node changes its tets' volumes: the mass, forces and stiffness all differ; the
    // message names the largest.
    EXPECT_TRUE(message.find("mass") != std::string::npos || message.find("stiffness") != std::string::npos ||
                message.find("forces") != std::string::npos)
        << message;
  }
}

TEST(SimulationVerify, SolutionDifferencesAreRelativeToTheStepsChange) {
  fem::FemState start;
  start.positions = Eigen::VectorXd::Zero(3);
  start.velocities = Eigen::VectorXd::Zero(3);
  fem::FemState rebuilt = start, local = start;
  rebuilt.velocities << 2.0, 0.0, 0.0;
  rebuilt.positions << 0.02, 0.0, 0.0;
  local.velocities << 2.0, 1e-6, 0.0;
  local.positions = rebuilt.positions;
  const std::vector<QuantityDifference> d = compare_solutions(start, local, rebuilt);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_DOUBLE_EQ(d[0].relative_difference, 0.5e-6);  // 1e-6 against a change of 2
  EXPECT_EQ(d[1].relative_difference, 0.0);
  EXPECT_EQ(largest_difference(d).quantity, "velocities after the step");
  // Against no change at all, any difference is infinite (nothing to be relative to).
  local.positions << 0.02, 1e-9, 0.0;
  rebuilt.positions = start.positions;
  EXPECT_TRUE(std::isinf(compare_solutions(start, local, rebuilt)[1].relative_difference));
  // The tolerance follows the solver: direct 1e-9, iterative 1e4 x its residual tolerance.
  fem::IntegratorOptions options;
  options.linear_solver_options.relative_tolerance = 1e-10;
  EXPECT_EQ(solution_tolerance("cholmod", options, "backward-euler"), 1e-9);
  EXPECT_DOUBLE_EQ(solution_tolerance("pcg-jacobi", options, "backward-euler"), 1e-6);
}

}  // namespace
}  // namespace softcut::coupling
