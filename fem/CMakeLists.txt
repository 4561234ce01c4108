set(fem_sources
  # ---- mesh core ----
  src/tet_mesh.cpp
  src/tet_mesh_validate.cpp
  src/mesh_generators.cpp
  src/topology_change.cpp
  src/edge_bisection.cpp
  # ---- quality ----
  src/tet_quality.cpp
  src/mesh_quality.cpp
  # ---- physics ----
  src/material.cpp
  src/tet_rest_data.cpp
  src/polar_decomposition.cpp
  src/corotational_tet.cpp
  src/corotational_tet_batch.cpp
  src/fem_state.cpp
  src/elastic_body.cpp
  src/stiffness_pattern.cpp
  src/tet_coloring.cpp
  src/mass_matrix.cpp
  src/corotational_assembler.cpp
  src/dirichlet_constraints.cpp
  src/fem_system.cpp
  src/linear_solver.cpp
  src/cholmod_solver.cpp
  src/cholmod_factor_update.cpp
  src/eigen_ldlt_solver.cpp
  src/pcg_solver.cpp
  src/worker_team.cpp
  src/system_matrix.cpp
  src/integrator.cpp
  src/implicit_integrators.cpp
  src/explicit_integrators.cpp
  src/sundials_arkode_integrator.cpp
  src/stability_probes.cpp
)
# ---- physics ---- (std::thread runs the threaded assembly; CHOLMOD backs the cholmod linear
# solver; SUNDIALS ARKODE backs the sundials-arkode integrator)
softcut_library(fem
  SOURCES ${fem_sources}
  PUBLIC_DEPENDS Eigen3::Eigen
  PRIVATE_DEPENDS Threads::Threads CHOLMOD::CHOLMOD SUNDIALS::arkode SUNDIALS::nvecserial
)
