# Benchmarks (not tests): run by hand, figures go to the benchmark report.

# The physics baseline: MuJoCo wall time per push (docs/datagen.md).
add_executable(pushgn-bench-physics physics_bench.cpp)
target_link_libraries(pushgn-bench-physics PRIVATE pushgn_datagen nlohmann_json::nlohmann_json)

# The model benchmark against LibTorch and the reference (docs/performance.md).
include(pushgn_bench.cmake)
