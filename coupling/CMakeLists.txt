# Topology-change events -> local FEM update, and the co-simulation step (DESIGN.md). Knows both
# the FEM and the cutter; neither knows it.
softcut_library(coupling
  SOURCES
    src/simulation.cpp
    src/rebuild_verification.cpp
    src/incision_lag.cpp
  PUBLIC_DEPENDS softcut::fem softcut::cutting
)
