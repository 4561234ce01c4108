# Topology-change events and the co-simulation step (issue "Co-simulation"). Header-only until its
# first sources land; it already depends on both libraries it couples.
add_library(softcut_coupling INTERFACE)
add_library(softcut::coupling ALIAS softcut_coupling)
target_link_libraries(softcut_coupling INTERFACE softcut::fem softcut::cutting)
