// The assembler (batched kernel, block-indexed scatter, row-ownership threads) against a plain
// reference assembly written here: the scalar kernel corotational_tet_tangent per tet, summed
// through triplets into a CSR matrix and a dense force vector. On a beam and on the real meshes
// of ../shared/data, in deformed states that mix every kernel path (near a rotation, far from
// it, inverted tets), serial and on two threads, in both stiffness modes.

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cctype>
#include <random>
#include <string>
#include <vector>

#include "softcut/fem/corotational_assembler.h"
#include "softcut/fem/fem_state.h"
#include "softcut/fem/mesh_generators.h"
#include "softcut/scenes/mesh_reader.h"
#include "test_data.h"

namespace softcut::fem {
namespace {

const Material kMaterial{.youngs_modulus = 1e4, .poisson_ratio = 0.45, .density = 1000};

struct ReferenceAssembly {
  SparseMatrix stiffness;
  Eigen::VectorXd forces;
  double elastic_energy = 0.0;
  int inverted_tets = 0;
};

ReferenceAssembly reference_assembly(const ElasticBody& body, const Eigen::VectorXd& x, StiffnessMode mode) {
  const TetMesh& mesh = body.mesh();
  const auto dofs = static_cast<Eigen::Index>(3 * mesh.num_nodes());
  ReferenceAssembly result;
  result.forces = Eigen::VectorXd::Zero(dofs);
  std::vector<Eigen::Triplet<double, int>> triplets;
  mesh.for_each_tet([&](TetId tet, const TetNodes& nodes) {
    const CorotationalTetTangent element =
        corotational_tet_tangent(body.rest_data(tet), gather_tet_positions(nodes, x), mode);
    for (int r = 0; r < 12; ++r) {
      const int row = 3 * nodes[r / 3] + r % 3;
      result.forces(row) += element.forces(r);
      for (int c = 0; c < 12; ++c) triplets.emplace_back(row, 3 * nodes[c / 3] + c % 3, element.stiffness(r, c));
    }
    result.elastic_energy += element.elastic_energy;
    result.inverted_tets += element.deformation_determinant <= 0.0 ? 1 : 0;
  });
  result.stiffness.resize(dofs, dofs);
  result.stiffness.setFromTriplets(triplets.begin(), triplets.end());
  return result;
}

// A rotation by 0.8 rad, a stretch and bend of up to 30% (far from a rotation in the stretched
// part), nodal noise of `noise` times the mesh size, and `pushed` nodes moved by 20% of the size
// (inverting some of their tets).
Eigen::VectorXd deformed(const TetMesh& mesh, double noise, int pushed, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::AlignedBox3d box;
  for (const Vec3& p : mesh.rest_positions()) box.extend(p);
  const double size = box.diagonal().norm();
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.8, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  Eigen::VectorXd x = make_rest_state(mesh).positions;
  for (Eigen::Index node = 0; node < x.size() / 3; ++node) {
    const Vec3 p = x.segment<3>(3 * node) - box.min();
    const double along = p.x() / box.diagonal().x();  // 0 .. 1
    const Vec3 bent(p.x() * (1.0 + 0.3 * along * along), p.y() + 0.1 * size * along * along, p.z());
    x.segment<3>(3 * node) = rotation * bent + noise * size * Vec3(uniform(rng), uniform(rng), uniform(rng));
  }
  std::uniform_int_distribution<Eigen::Index> pick(0, x.size() / 3 - 1);
  for (int k = 0; k < pushed; ++k)
    x.segment<3>(3 * pick(rng)) += 0.2 * size * Vec3(uniform(rng), uniform(rng), uniform(rng)).normalized();
  return x;
}

// Every tet's contributions are rounded differently in the two assemblies (batch lanes differ
// from the scalar kernel by rounding, and the reference sums its triplets in another order), so
// they agree to rounding: 1e-12 relative to the norm of the matrix / force vector / energy.
constexpr double kTolerance = 1e-12;

// `rest_length` > 0: x is the rest state, where forces and energy are zero up to rounding, so
// they are compared with the scale of the terms that cancel, |K| rest_length (and times
// rest_length again for the energy), rest_length being the edge length.
void expect_matches_reference(const ElasticBody& body, const Eigen::VectorXd& x, const std::string& what,
                              double rest_length = 0.0) {
  CorotationalAssembler assembler(body);
  for (StiffnessMode mode : {StiffnessMode::warped, StiffnessMode::exact_tangent}) {
    const ReferenceAssembly reference = reference_assembly(body, x, mode);
    ASSERT_GT(reference.stiffness.norm(), 0.0);
    for (int threads : {1, 2}) {
      SCOPED_TRACE(::testing::Message() << what << ", " << (mode == StiffnessMode::warped ? "warped" : "exact")
                                        << ", " << threads << " threads");
      assembler.set_num_threads(threads);
      ElasticForces forces;
      SparseMatrix stiffness = assembler.pattern().make_matrix();
      // Values left from a previous call must be overwritten, not added to.
      std::fill(stiffness.valuePtr(), stiffness.valuePtr() + stiffness.nonZeros(), 1.0);
      assembler.assemble_tangent(x, mode, forces, stiffness);
      EXPECT_LT((stiffness - reference.stiffness).norm(), kTolerance * reference.stiffness.norm());
      const double force_scale =
          rest_length > 0.0 ? reference.stiffness.norm() * rest_length : reference.forces.norm();
      const double energy_scale =
          rest_length > 0.0 ? force_scale * rest_length : reference.elastic_energy;
      EXPECT_LT((forces.forces - reference.forces).norm(), kTolerance * force_scale);
      EXPECT_NEAR(forces.elastic_energy, reference.elastic_energy, kTolerance * energy_scale);
      EXPECT_EQ(forces.inverted_tets, reference.inverted_tets);
      ElasticForces forces_only;
      assembler.assemble_forces(x, forces_only);
      EXPECT_EQ(forces_only.forces, forces.forces);
    }
  }
}

TEST(AssemblyAgainstReference, BeamInEveryKernelRegime) {
  const TetMesh mesh = make_beam_mesh(3);
  const ElasticBody body(mesh, kMaterial);
  // Small noise: mostly Newton-Schulz tets; the bend's far end is past it (Higham); pushed nodes
  // invert tets (SVD).
  const Eigen::VectorXd x = deformed(mesh, 0.002, 6, 3);
  ElasticForces forces;
  CorotationalAssembler(body).assemble_forces(x, forces);
  EXPECT_GT(forces.inverted_tets, 0);
  expect_matches_reference(body, x, "beam");
  expect_matches_reference(body, make_rest_state(mesh).positions, "beam at rest", 1.0 / 3.0);
}

class AssemblyAgainstReferenceOnRealMeshes : public ::testing::TestWithParam<std::string> {};

TEST_P(AssemblyAgainstReferenceOnRealMeshes, SerialAndThreadedMatchTheReference) {
  SOFTCUT_EXTERNAL_FILE_OR_RETURN(file, GetParam());
  const TetMesh mesh = scenes::read_mesh(file).mesh;
  const ElasticBody body(mesh, kMaterial);
  expect_matches_reference(body, deformed(mesh, 0.001, 4, 5), GetParam());
}

INSTANTIATE_TEST_SUITE_P(SharedData, AssemblyAgainstReferenceOnRealMeshes,
                         ::testing::Values("sofa/liver.msh", "ipc/bar-2523.msh"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param.substr(info.param.find('/') + 1);
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
}  // namespace softcut::fem
