find_package(benchmark REQUIRED)

# FEM kernels, assembly and one backward Euler step per linear solver on cantilever beams
# (issue 3). Run: ./benchmarks/fem_benchmarks --benchmark_repetitions=3
#                   --benchmark_report_aggregates_only=true
add_executable(fem_benchmarks fem_benchmark.cpp)
target_link_libraries(fem_benchmarks PRIVATE softcut::fem benchmark::benchmark softcut_compile_options)
