# ---- mesh core ----
softcut_add_test(fem_mesh_tests
  SOURCES tet_mesh_test.cpp mesh_generators_test.cpp topology_change_test.cpp
  LIBS softcut::fem)
# ---- physics ----
softcut_add_test(fem_physics_tests
  SOURCES corotational_tet_test.cpp corotational_assembly_test.cpp linear_solver_test.cpp
    integrator_test.cpp factor_modification_test.cpp linear_model_test.cpp symmetric_storage_test.cpp
  LIBS softcut::fem)
# Validation against theory (beams), and on the real meshes of ../shared/data (read through
# softcut::scenes, hence a separate executable).
softcut_add_test(fem_validation_tests
  SOURCES cantilever_validation_test.cpp dynamics_validation_test.cpp
  LIBS softcut::fem)
softcut_add_test(fem_validation_sweeps
  SOURCES validation_sweeps_test.cpp
  LIBS softcut::fem
  LABELS long)
softcut_add_test(fem_real_mesh_tests
  SOURCES real_mesh_physics_test.cpp assembly_reference_test.cpp
  LIBS softcut::fem softcut::scenes)
# The local update after a cut against a rebuild: random edits, and real cuts made by the cutter
# on box meshes and the real meshes of ../shared/data.
softcut_add_test(fem_topology_update_tests
  SOURCES topology_update_test.cpp
  LIBS softcut::fem softcut::cutting softcut::scenes)
# ---- quality ----
softcut_add_test(fem_quality_tests
  SOURCES tet_quality_test.cpp mesh_quality_test.cpp
  LIBS softcut::fem)
softcut_add_test(fem_quality_vs_vtk_tests
  SOURCES quality_vs_vtk_test.cpp
  LIBS softcut::fem softcut::scenes ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS fem_quality_vs_vtk_tests MODULES ${VTK_LIBRARIES})
