# ---- cutting: state machine ----
softcut_add_test(cutting_state_machine_tests
  SOURCES
    tet_symmetry_test.cpp
    cut_state_test.cpp
    canonical_form_test.cpp
    state_machine_test.cpp
    readme_tables_test.cpp
  LIBS softcut::cutting softcut_cutting_tables)

# ---- cutting: single-tet subdivision patterns ----
softcut_add_test(cutting_pattern_tests
  SOURCES
    planar_cut.cpp
    subdivision_pattern_test.cpp
  LIBS softcut::cutting)

# ---- cutting: geometry (predicates, blade sweep, spatial grid) and the MES through-cut ----
softcut_add_test(cutting_geometry_tests
  SOURCES
    exact_predicates_test.cpp
    symbolic_perturbation_test.cpp
    segment_triangle_test.cpp
    blade_trajectory_test.cpp
    spatial_grid_test.cpp
    mes_through_cut_test.cpp
    element_deletion_test.cpp
    nearest_node_test.cpp
    cutter_variant_test.cpp
  LIBS softcut::cutting)

# ---- cutting: progressive cutting across steps ----
softcut_add_test(cutting_progressive_tests
  SOURCES progressive_cutter_test.cpp deformed_cut_test.cpp hybrid_cut_test.cpp
    non_progressive_cutter_test.cpp snapping_test.cpp degenerate_contact_test.cpp
    true_hybrid_test.cpp blade_reversal_test.cpp blade_tip_test.cpp symmetric_subdivision_test.cpp
  LIBS softcut::cutting)

# ---- cutting: cuts of the real meshes in ../shared/data ----
softcut_add_test(cutting_real_mesh_tests
  SOURCES real_mesh_cut_test.cpp
  LIBS softcut::cutting softcut::scenes)
# The random sweeps of the real meshes at length (label long, skipped by CI).
softcut_add_test(cutting_real_mesh_sweeps
  SOURCES real_mesh_sweep_long_test.cpp
  LIBS softcut::cutting softcut::scenes
  LABELS long)
