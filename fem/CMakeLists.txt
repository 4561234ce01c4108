set(fem_sources
  # ---- mesh core ----
  src/tet_mesh.cpp
  src/tet_mesh_validate.cpp
  src/mesh_generators.cpp
  src/topology_change.cpp
  # ---- quality ----
  src/tet_quality.cpp
  src/mesh_quality.cpp
)
softcut_library(fem
  SOURCES ${fem_sources}
  PUBLIC_DEPENDS Eigen3::Eigen
)
