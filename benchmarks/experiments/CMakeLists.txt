# Experiment drivers (issue 5). Each has a script beside it that runs it, plots with gnuplot and
# writes benchmarks/results/<name>/report.md; the scripts name their commands.

# Solver stability per cutting variant after the same cut (item 2): solver_stability.sh.
add_executable(solver_stability solver_stability.cpp stability_results.cpp)
target_link_libraries(solver_stability PRIVATE softcut::scenes softcut::coupling softcut_compile_options)

# FEM step and cut step time against mesh size (item 4): scaling.sh.
add_executable(scaling_experiment scaling_experiment.cpp)
target_link_libraries(scaling_experiment PRIVATE softcut::coupling softcut_compile_options)

# Time per step against error relative to a reference run, one knob at a time (item 3):
# speed_accuracy.sh.
add_executable(speed_accuracy speed_accuracy.cpp)
target_link_libraries(speed_accuracy PRIVATE softcut::scenes softcut::coupling softcut_compile_options)
