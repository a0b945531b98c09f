# Benchmarks (not tests): run by hand, figures go to the benchmark report.

# The physics baseline: MuJoCo wall time per push (docs/datagen.md).
add_executable(pushgn-bench-physics physics_bench.cpp)
target_link_libraries(pushgn-bench-physics PRIVATE pushgn_datagen nlohmann_json::nlohmann_json)

# The accuracy floor of our physics: what no model of the push-frame input can beat (docs/accuracy.md, "The accuracy floor").
add_executable(pushgn-bench-noise-floor pushgn_bench_noise_floor.cpp ${PROJECT_SOURCE_DIR}/tools/cli/args.cpp)
target_include_directories(pushgn-bench-noise-floor PRIVATE ${PROJECT_SOURCE_DIR}/tools/cli)
target_link_libraries(pushgn-bench-noise-floor PRIVATE pushgn_planner_tools pushgn_accuracy pushgn_dataset)

# The model benchmark against LibTorch and the reference (docs/performance.md).
include(pushgn_bench.cmake)

# Another engine's outcomes for the MuJoCo-trained models (docs/accuracy.md, "Another simulator"):
# built where Debian's libbullet-dev is installed; a benchmark peer like oneDNN, never linked by
# the runtime.
find_package(Bullet QUIET)
if(BULLET_FOUND AND TARGET pushgn_accuracy)
  add_library(pushgn_bullet_push STATIC bullet_push.cpp)
  target_include_directories(pushgn_bullet_push PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(pushgn_bullet_push SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
  target_link_libraries(pushgn_bullet_push PUBLIC pushgn_planner_tools PRIVATE ${BULLET_LIBRARIES})
  add_executable(pushgn-bench-bullet pushgn_bench_bullet.cpp)
  target_link_libraries(pushgn-bench-bullet PRIVATE pushgn_bullet_push pushgn_accuracy)
else()
  message(STATUS "pushgn-bench-bullet not built (needs Debian's libbullet-dev)")
endif()
