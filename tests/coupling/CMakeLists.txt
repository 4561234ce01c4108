# ---- co-simulation ----
softcut_add_test(coupling_tests
  SOURCES simulation_test.cpp
  LIBS softcut::coupling)
