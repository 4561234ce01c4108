# ---- co-simulation ----
softcut_add_test(coupling_tests
  SOURCES simulation_test.cpp incision_lag_test.cpp
  LIBS softcut::coupling)
# A partial incision into the real liver mesh of ../shared/data (read through softcut::scenes).
softcut_add_test(coupling_real_mesh_tests
  SOURCES liver_incision_test.cpp
  LIBS softcut::coupling softcut::scenes)
# Random incisions into the real meshes in verification mode, for every integrator / solver pair
# (a sweep: label long, skipped by CI).
softcut_add_test(coupling_verify_sweeps
  SOURCES verify_sweep_test.cpp
  LIBS softcut::coupling softcut::scenes
  LABELS long)
