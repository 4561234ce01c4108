# The hybrid cutter (issue "Hybrid cutter"). So far: the per-tet state machine, its tables and
# the single-tet subdivision patterns.
softcut_library(cutting
  SOURCES
    src/tet_symmetry.cpp
    src/cut_state.cpp
    src/cut_event.cpp
    src/canonical_form.cpp
    src/state_catalog.cpp
    src/state_machine.cpp
    src/pattern_node.cpp
    src/canonical_patterns.cpp
    src/subdivision_pattern.cpp
    src/exact_predicates.cpp
    src/blade.cpp
    src/blade_trajectory.cpp
    src/symbolic_perturbation.cpp
    src/segment_triangle.cpp
    src/spatial_grid.cpp
    src/tracking_grid.cpp
    src/cut_geometry.cpp
    src/mes_through_cut.cpp
    src/edge_refinement.cpp
    src/incision.cpp
    src/snapped_cut_pattern.cpp
    src/step_observation.cpp
    src/cut_point_placement.cpp
    src/progressive_cutter.cpp
    src/derived_nodes.cpp
    src/non_progressive_cutter.cpp
    src/opening_prediction.cpp
    src/opening_order.cpp
    src/element_deletion.cpp
    src/nearest_node_cutter.cpp
    src/cutter_variant.cpp
    src/node_positions.cpp
    src/topology_change.cpp
  PUBLIC_DEPENDS softcut::fem
)

# The markdown tables of cutting/README.md, printed from the machine's own data by
# `cutting_tables`; tests/cutting checks that the README still matches.
add_library(softcut_cutting_tables STATIC tools/state_tables_markdown.cpp)
target_include_directories(softcut_cutting_tables PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools)
target_link_libraries(softcut_cutting_tables PUBLIC softcut::cutting PRIVATE softcut_compile_options)

add_executable(cutting_tables tools/cutting_tables.cpp)
target_link_libraries(cutting_tables PRIVATE softcut_cutting_tables softcut_compile_options)
