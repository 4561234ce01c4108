# ---- mesh files ----
softcut_add_test(scenes_mesh_file_tests
  SOURCES
    gmsh_reader_test.cpp
    tetgen_reader_test.cpp
    medit_reader_test.cpp
    vtk_reader_test.cpp
    mesh_writer_test.cpp
    real_mesh_files_test.cpp
  LIBS softcut::scenes ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS scenes_mesh_file_tests MODULES ${VTK_LIBRARIES})

# The contract for external data: when SOFTCUT_EXTERNAL_DATA is set and a file is missing, the
# tests that need it fail rather than skip. Run them against an empty folder and expect gtest's
# "is set but ... is missing" failure for every one of the four meshes.
add_test(NAME scenes_missing_external_data_fails
  COMMAND scenes_mesh_file_tests --gtest_filter=*RealMeshFile.LoadsWithListedCounts*)
set_tests_properties(scenes_missing_external_data_fails PROPERTIES
  ENVIRONMENT "SOFTCUT_EXTERNAL_DATA=${CMAKE_CURRENT_BINARY_DIR}/no-such-data-folder"
  PASS_REGULAR_EXPRESSION "4 FAILED TESTS"
  LABELS unit)

# ---- scenes ----
softcut_add_test(scenes_scene_tests
  SOURCES json_reader_test.cpp scene_test.cpp run_output_test.cpp mesh_picture_test.cpp
  LIBS softcut::scenes)
