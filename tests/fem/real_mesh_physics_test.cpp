// The corotational FEM on the real meshes of ../shared/data (meshes nobody here wrote): rigid
// invariance in both stiffness modes, the rest stiffness null space, the patch test, and the
// assembled force and exact tangent against finite differences on random deformed states.

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "softcut/fem/corotational_assembler.h"
#include "softcut/fem/fem_state.h"
#include "softcut/scenes/mesh_reader.h"
#include "test_data.h"

namespace softcut::fem {
namespace {

const Material kMaterial{.youngs_modulus = 1e4, .poisson_ratio = 0.45, .density = 1000};

// Per node, the smallest altitude (3 V / face area) of the tets around it: the local length scale
// that perturbations are measured against, so that the slivers of liver2 and bunny are not
// inverted by the noise.
Eigen::VectorXd local_length_scales(const TetMesh& mesh) {
  Eigen::VectorXd smallest = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(mesh.num_nodes()),
                                                       std::numeric_limits<double>::infinity());
  mesh.for_each_tet([&](TetId tet, const TetNodes& nodes) {
    const double volume = mesh.signed_volume(tet);
    for (int a = 0; a < 4; ++a) {
      const Vec3& p = mesh.rest_position(nodes[(a + 1) % 4]);
      const Vec3& q = mesh.rest_position(nodes[(a + 2) % 4]);
      const Vec3& r = mesh.rest_position(nodes[(a + 3) % 4]);
      const double altitude = 3.0 * volume / (0.5 * (q - p).cross(r - p).norm());
      for (NodeId node : nodes) smallest(node) = std::min(smallest(node), altitude);
    }
  });
  return smallest;
}

double bounding_box_diagonal(const TetMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const Vec3& p : mesh.rest_positions()) box.extend(p);
  return box.diagonal().norm();
}

// A large smooth deformation (rotation by 0.8 rad, stretch up to 20%, shear and a quadratic bend
// over the mesh size) plus independent nodal noise of 10% of the local length scale: every tet has
// a different F, far from a rotation, and none is inverted.
Eigen::VectorXd random_deformed_positions(const TetMesh& mesh, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const Eigen::VectorXd local = local_length_scales(mesh);
  const double size = bounding_box_diagonal(mesh);
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.8, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  Eigen::Matrix3d stretch;
  stretch << 1.2, 0.1, 0.0, -0.05, 0.9, 0.1, 0.0, 0.05, 1.1;
  Eigen::VectorXd x(3 * static_cast<Eigen::Index>(mesh.num_nodes()));
  for (Eigen::Index node = 0; node < x.size() / 3; ++node) {
    const Vec3 p = mesh.rest_position(static_cast<NodeId>(node));
    const Vec3 bent = stretch * p + Vec3(0.0, 0.2 * p.x() * p.x() / size, 0.0);
    x.segment<3>(3 * node) = rotation * bent + 0.1 * local(node) * Vec3(uniform(rng), uniform(rng), uniform(rng));
  }
  return x;
}

class RealMeshPhysics : public ::testing::TestWithParam<std::string> {
 protected:
  // Returns false (the test then ends: failed if the data is required, skipped otherwise) when the
  // file is missing.
  bool load() {
    const std::filesystem::path file = testing::external_mesh(GetParam());
    if (file.empty()) {
      if (!testing::external_data_required()) skipped_ = true;
      return false;
    }
    mesh_ = scenes::read_mesh(file).mesh;
    return true;
  }
  TetMesh mesh_;
  bool skipped_ = false;
};

#define LOAD_OR_RETURN()                                               \
  if (!load()) {                                                       \
    if (skipped_) GTEST_SKIP() << "external data not found; set SOFTCUT_EXTERNAL_DATA"; \
    return;                                                            \
  }

TEST_P(RealMeshPhysics, RigidMotionGivesZeroForceInBothModesAndRestStiffnessAnnihilatesRigidModes) {
  LOAD_OR_RETURN();
  const ElasticBody body(mesh_, kMaterial);
  const CorotationalAssembler assembler(body);
  const Eigen::VectorXd rest = make_rest_state(mesh_).positions;
  const Eigen::Index dofs = rest.size();

  // Force scale: a uniform 10% stretch along x.
  Eigen::VectorXd stretched = rest;
  for (Eigen::Index node = 0; node < dofs / 3; ++node) stretched(3 * node) *= 1.1;
  ElasticForces reference;
  assembler.assemble_forces(stretched, reference);
  const double force_scale = reference.forces.norm();
  ASSERT_GT(force_scale, 0.0);

  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(2.1, Vec3(-0.3, 1.0, 0.4).normalized()).toRotationMatrix();
  const Vec3 translation(3.0, -1.0, 7.0);
  Eigen::VectorXd moved(dofs);
  for (Eigen::Index node = 0; node < dofs / 3; ++node)
    moved.segment<3>(3 * node) = rotation * rest.segment<3>(3 * node) + translation;

  for (StiffnessMode mode : {StiffnessMode::warped, StiffnessMode::exact_tangent}) {
    ElasticForces at_rigid;
    SparseMatrix stiffness = assembler.pattern().make_matrix();
    assembler.assemble_tangent(moved, mode, at_rigid, stiffness);
    // 1e-10 relative (issue 3): the rotation is recovered to rounding, so the forces are rounding.
    EXPECT_LT(at_rigid.forces.norm(), 1e-10 * force_scale) << "mode " << static_cast<int>(mode);
    EXPECT_EQ(at_rigid.inverted_tets, 0);

    // K at the rest shape annihilates the three translations and three infinitesimal rotations.
    ElasticForces at_rest;
    assembler.assemble_tangent(rest, mode, at_rest, stiffness);
    for (int k = 0; k < 3; ++k) {
      Eigen::VectorXd translation_mode = Eigen::VectorXd::Zero(dofs);
      Eigen::VectorXd rotation_mode = Eigen::VectorXd::Zero(dofs);
      for (Eigen::Index node = 0; node < dofs / 3; ++node) {
        translation_mode(3 * node + k) = 1.0;
        rotation_mode.segment<3>(3 * node) = Vec3::Unit(k).cross(Vec3(rest.segment<3>(3 * node)));
      }
      // Relative to |K| |mode|: exact up to rounding of the sums over the tets.
      EXPECT_LT((stiffness * translation_mode).norm(), 1e-10 * stiffness.norm() * translation_mode.norm());
      EXPECT_LT((stiffness * rotation_mode).norm(), 1e-10 * stiffness.norm() * rotation_mode.norm());
    }
  }
}

// Patch test: x = A X + b gives every tet F = A exactly, the same energy density, and zero net
// force at every interior node. Tolerances: F to 1e-10 (rounding of Ds Dm^-1 on the smallest
// tets, whose Dm^-1 is large), energy density 1e-9 relative, interior forces 1e-9 of the largest.
TEST_P(RealMeshPhysics, PatchTestGivesConstantStrainAndBalancedInteriorNodes) {
  LOAD_OR_RETURN();
  const ElasticBody body(mesh_, kMaterial);
  const CorotationalAssembler assembler(body);
  Eigen::Matrix3d affine;
  affine << 1.05, 0.02, -0.01, 0.03, 0.97, 0.04, 0.0, -0.02, 1.02;
  Eigen::VectorXd x = make_rest_state(mesh_).positions;
  for (Eigen::Index node = 0; node < x.size() / 3; ++node)
    x.segment<3>(3 * node) = affine * x.segment<3>(3 * node) + Vec3(0.3, -0.1, 2.0);
  ElasticForces forces;
  assembler.assemble_forces(x, forces);
  const double force_scale = forces.forces.cwiseAbs().maxCoeff();
  double density = -1.0;
  mesh_.for_each_tet([&](TetId tet, const TetNodes& nodes) {
    const TetRestData& rest = body.rest_data(tet);
    EXPECT_LT((deformation_gradient(rest, gather_tet_positions(nodes, x)) - affine).norm(), 1e-10) << "tet " << tet;
    const double tet_density = forces.tet_energies[static_cast<std::size_t>(tet)] / rest.volume;
    if (density < 0.0) density = tet_density;
    EXPECT_NEAR(tet_density, density, 1e-9 * density) << "tet " << tet;
  });
  const std::vector<bool> surface = mesh_.surface_node_flags();
  int interior = 0;
  for (std::size_t node = 0; node < mesh_.num_nodes(); ++node) {
    if (surface[node] || mesh_.tets_of_node(static_cast<NodeId>(node)).empty()) continue;
    ++interior;
    EXPECT_LT(forces.forces.segment<3>(3 * static_cast<Eigen::Index>(node)).norm(), 1e-9 * force_scale)
        << "node " << node;
  }
  EXPECT_GT(interior, 0);
}

// Directional central differences on random deformed states: for random directions d (scaled
// per node by the local length scale), -(E(x + h d) - E(x - h d)) / 2h = f . d and
// -(f(x + h d) - f(x - h d)) / 2h = K d with the exact tangent, to 1e-6 relative (issue 3).
// With h = 1e-6 (d is already in units of the local size) the truncation error is ~1e-12 and the
// rounding error ~1e-16 / 1e-6 = 1e-10 relative, so 1e-6 is safe and still catches any wrong term.
TEST_P(RealMeshPhysics, ForceAndExactTangentMatchFiniteDifferencesOnRandomDeformedStates) {
  LOAD_OR_RETURN();
  const ElasticBody body(mesh_, kMaterial);
  const CorotationalAssembler assembler(body);
  const Eigen::VectorXd local = local_length_scales(mesh_);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  constexpr double kStep = 1e-6;
  for (unsigned state = 0; state < 2; ++state) {
    const Eigen::VectorXd x = random_deformed_positions(mesh_, 100 + state);
    ElasticForces at_x, plus, minus;
    SparseMatrix stiffness = assembler.pattern().make_matrix();
    assembler.assemble_tangent(x, StiffnessMode::exact_tangent, at_x, stiffness);
    ASSERT_EQ(at_x.inverted_tets, 0);
    ASSERT_EQ(at_x.warped_fallback_tets, 0);
    for (int trial = 0; trial < 2; ++trial) {
      Eigen::VectorXd direction(x.size());
      for (Eigen::Index i = 0; i < x.size(); ++i) direction(i) = local(i / 3) * uniform(rng);
      assembler.assemble_forces(x + kStep * direction, plus);
      assembler.assemble_forces(x - kStep * direction, minus);
      const Eigen::VectorXd tangent_action = stiffness * direction;
      const Eigen::VectorXd force_difference = -(plus.forces - minus.forces) / (2 * kStep);
      EXPECT_LT((force_difference - tangent_action).norm() / tangent_action.norm(), 1e-6)
          << "state " << state << " trial " << trial;
      const double power = at_x.forces.dot(direction);
      const double energy_difference = -(plus.elastic_energy - minus.elastic_energy) / (2 * kStep);
      EXPECT_NEAR(energy_difference, power, 1e-6 * std::abs(power)) << "state " << state << " trial " << trial;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SharedData, RealMeshPhysics,
                         ::testing::Values("sofa/liver.msh", "sofa/liver2.msh", "ipc/bunny.msh",
                                           "ipc/bar-2523.msh"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           std::replace_if(name.begin(), name.end(),
                                           [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
                           return name;
                         });

}  // namespace
}  // namespace softcut::fem
