find_package(benchmark REQUIRED)

# FEM kernels, assembly and one backward Euler step per linear solver on cantilever beams
# (issue 3). Run: ./benchmarks/fem_benchmarks --benchmark_repetitions=3
#                   --benchmark_report_aggregates_only=true
add_executable(fem_benchmarks fem_benchmark.cpp)
target_link_libraries(fem_benchmarks PRIVATE softcut::fem benchmark::benchmark softcut_compile_options)

# Where one backward Euler step spends its time per linear solver: setup, solve, assembly, the
# rest (issue 3). Run: OPENBLAS_NUM_THREADS=1 ./benchmarks/step_breakdown_benchmarks
#                   --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
add_executable(step_breakdown_benchmarks step_breakdown_benchmark.cpp)
target_link_libraries(step_breakdown_benchmarks PRIVATE softcut::fem benchmark::benchmark softcut_compile_options)

# ---- cutting ----
# One cutter step against mesh size (1k .. 100k tets) at a fixed hand-speed blade, per variant
# (issue 6). Run: ./benchmarks/cutting_benchmarks --benchmark_repetitions=3
#                   --benchmark_report_aggregates_only=true
add_executable(cutting_benchmarks cutting_benchmark.cpp)
target_link_libraries(cutting_benchmarks PRIVATE softcut::cutting benchmark::benchmark
                      softcut_compile_options)

# ---- experiments (issue 5): drivers that write CSV, plots and report.md under benchmarks/results/ ----
add_subdirectory(experiments)
