# The hybrid cutter (issue "Hybrid cutter"). Until its first sources land this is a header-only
# target so that the architecture's four targets exist and depend on each other as DESIGN.md says.
add_library(softcut_cutting INTERFACE)
add_library(softcut::cutting ALIAS softcut_cutting)
target_link_libraries(softcut_cutting INTERFACE softcut::fem)
