# ---- mesh files ----
softcut_add_test(scenes_mesh_file_tests
  SOURCES gmsh_reader_test.cpp
  LIBS softcut::scenes)
