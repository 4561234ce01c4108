# ---- mesh core ----
softcut_add_test(fem_mesh_tests
  SOURCES tet_mesh_test.cpp mesh_generators_test.cpp topology_change_test.cpp
  LIBS softcut::fem)
# ---- quality ----
softcut_add_test(fem_quality_tests
  SOURCES tet_quality_test.cpp mesh_quality_test.cpp
  LIBS softcut::fem)
softcut_add_test(fem_quality_vs_vtk_tests
  SOURCES quality_vs_vtk_test.cpp
  LIBS softcut::fem softcut::scenes ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS fem_quality_vs_vtk_tests MODULES ${VTK_LIBRARIES})
