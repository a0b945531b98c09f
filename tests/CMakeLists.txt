# Test suite: GoogleTest executables registered with CTest.
find_package(GTest QUIET)
if(NOT GTest_FOUND)  # the demo's lean install (scripts/install-deps.sh --planning)
  message(STATUS "GoogleTest not found (Debian: libgtest-dev): the tests are not built")
  return()
endif()
include(GoogleTest)

# pushgn_add_test(NAME SOURCES... [LIBS libs...]): one GoogleTest executable; its tests run
# from the source tree so they can read tests/data.
function(pushgn_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE pushgn pushgn_planner GTest::gtest GTest::gtest_main ${ARG_LIBS})
  # Tests may look inside the runtime (its private headers) to check internals.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src ${PROJECT_SOURCE_DIR}/tests)
  if(TARGET pushgn_cli)
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                         PROPERTIES ENVIRONMENT "PUSHGN_CLI=$<TARGET_FILE:pushgn_cli>")
  else()
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# --- Built with or without the tools (no MuJoCo, no CLI needed) ---

pushgn_add_test(runtime_tests
  SOURCES
    unit/test_geometry.cpp
    unit/test_graph.cpp
    unit/test_interaction_edges.cpp
    unit/test_box_axes.cpp
    unit/test_shape.cpp
    unit/test_node_inputs.cpp
    unit/test_shape_material_inputs.cpp
    unit/test_material_estimator.cpp
    unit/test_weights.cpp
    unit/test_reference_forward.cpp
    unit/test_predictor.cpp
    unit/test_trained_objects.cpp
    unit/test_json.cpp
    unit/test_c_api.cpp
  LIBS Eigen3::Eigen nlohmann_json::nlohmann_json)

# The shared libraries' exported names (docs/architecture.md, "Exports"). A static build checks
# shared copies linked from the static libraries' own objects, as a shared build links them.
if(BUILD_SHARED_LIBS)
  set(exports_runtime pushgn)
  set(exports_planner pushgn_planner)
else()
  set(exports_runtime pushgn_exports_runtime)
  set(exports_planner pushgn_exports_planner)
  add_library(pushgn_exports_runtime SHARED $<TARGET_OBJECTS:pushgn> $<TARGET_OBJECTS:pushgn_io>)
  target_link_libraries(pushgn_exports_runtime PRIVATE pushgn_kernels)
  target_link_options(pushgn_exports_runtime PRIVATE "LINKER:--exclude-libs,ALL")
  find_package(embree 3 REQUIRED)  # its imported target is the runtime folder's own
  add_library(pushgn_exports_planner SHARED $<TARGET_OBJECTS:pushgn_planner> $<TARGET_OBJECTS:pushgn_io>)
  target_link_libraries(pushgn_exports_planner PRIVATE pushgn_exports_runtime embree)
endif()
pushgn_add_test(export_tests SOURCES unit/test_exports.cpp)
target_compile_definitions(export_tests PRIVATE PUSHGN_RUNTIME_LIBRARY="$<TARGET_FILE:${exports_runtime}>"
                                                PUSHGN_PLANNER_LIBRARY="$<TARGET_FILE:${exports_planner}>"
                                                PUSHGN_PUBLIC_HEADERS="${PROJECT_SOURCE_DIR}/runtime/include/pushgn")
add_dependencies(export_tests ${exports_runtime} ${exports_planner})

# The push dataset format (tests/datagen/test_dataset_*: no simulator).
pushgn_add_test(dataset_tests
  SOURCES
    datagen/test_dataset_format.cpp
    datagen/test_dataset_stats.cpp
  LIBS pushgn_dataset)

# The planner: relations, goals, pre-filters, planning with an analytic model, C API, CLI.
pushgn_add_test(planner_tests
  SOURCES
    planner/test_relations.cpp
    planner/test_goal_parser.cpp
    planner/test_prefilter.cpp
    planner/test_planning_scene.cpp
    planner/test_planner.cpp
    planner/test_observation_filter.cpp
    planner/test_c_api_planner.cpp
  LIBS nlohmann_json::nlohmann_json)

# SIMD kernels and the batched executor (tests/kernels/).
add_subdirectory(kernels)

# Every worked example in a public header, compiled and run from the source tree.
add_executable(pushgn_extract_example header_examples/extract_example.cpp)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/header_examples)
# pushgn_header_example(HEADER c|cpp): a program and a test HeaderExample.<header>.
function(pushgn_header_example header lang)
  string(REPLACE "." "_" name "example_${header}")
  set(src ${CMAKE_CURRENT_BINARY_DIR}/header_examples/${name}.${lang})
  set(path ${PROJECT_SOURCE_DIR}/runtime/include/pushgn/${header})
  add_custom_command(OUTPUT ${src} COMMAND pushgn_extract_example ${path} ${src} ${lang}
                     DEPENDS pushgn_extract_example ${path} COMMENT "worked example of ${header}")
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE pushgn pushgn_planner)
  target_compile_options(${name} PRIVATE -Wno-unused)  # examples show values they do not use
  add_test(NAME HeaderExample.${header} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()
pushgn_header_example(pushgn.hpp cpp)
pushgn_header_example(planner.hpp cpp)
pushgn_header_example(byte_io.hpp cpp)
pushgn_header_example(shape.hpp cpp)
pushgn_header_example(node_inputs.hpp cpp)
pushgn_header_example(pushgn.h c)
pushgn_header_example(pushgn_planner.h c)

# --- The tools' tests: the CLI, the MuJoCo generator, evaluation, trainers, benchmarks ---
if(NOT PUSHGN_BUILD_TOOLS)
  message(STATUS "PUSHGN_BUILD_TOOLS=OFF: the kernel, runtime, planner and dataset tests only")
  return()
endif()

pushgn_add_test(cli_tests SOURCES unit/test_cli.cpp)
add_dependencies(cli_tests pushgn_cli)

# The MuJoCo data generator and its command (tests/datagen/).
pushgn_add_test(datagen_tests
  SOURCES
    datagen/test_generate.cpp
    datagen/test_physics.cpp
    datagen/test_cylinder_contacts.cpp
    datagen/test_config.cpp
  LIBS pushgn_datagen nlohmann_json::nlohmann_json)
pushgn_add_test(datagen_cli_tests SOURCES datagen/test_datagen_cli.cpp LIBS pushgn_dataset nlohmann_json::nlohmann_json)
add_dependencies(datagen_cli_tests pushgn_cli)
pushgn_add_test(noise_floor_tests SOURCES datagen/test_noise_floor_cli.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(noise_floor_tests PRIVATE PUSHGN_NOISE_FLOOR_BIN="$<TARGET_FILE:pushgn-bench-noise-floor>")
add_dependencies(noise_floor_tests pushgn-bench-noise-floor)

# The benchmarks' memory plans (pushgn-bench --plan, pushgn-bench-train --plan): nothing timed.
if(TARGET pushgn-bench AND TARGET pushgn-bench-train)
  pushgn_add_test(bench_plan_tests SOURCES bench/test_bench_plan.cpp LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(bench_plan_tests PRIVATE PUSHGN_BENCH_BIN="$<TARGET_FILE:pushgn-bench>"
                                                      PUSHGN_BENCH_TRAIN_BIN="$<TARGET_FILE:pushgn-bench-train>")
  add_dependencies(bench_plan_tests pushgn-bench pushgn-bench-train)
endif()

# Accuracy evaluation (`pushgn eval`, Table III) and the regression check of the shipped weights.
pushgn_add_test(accuracy_tests
  SOURCES
    trainer/test_accuracy.cpp
    trainer/test_regression_accuracy.cpp
    trainer/test_scene_pushers.cpp
  LIBS pushgn_accuracy nlohmann_json::nlohmann_json)
add_dependencies(accuracy_tests pushgn_cli)

# The native trainer: network, Adam, export, checkpoints, and the training loop on it (no Torch).
pushgn_add_test(native_trainer_tests
  SOURCES
    trainer/test_native_network.cpp
    trainer/test_native_checkpoint.cpp
    trainer/test_native_training.cpp
    trainer/test_training.cpp
    trainer/training_backends_native.cpp
  LIBS pushgn_native_trainer)
# Its own binary: it replaces the global operator new to count allocations.
pushgn_add_test(native_no_allocation_tests SOURCES trainer/test_native_no_allocation.cpp LIBS pushgn_native_trainer)

# The LibTorch trainer and exporter, built only where LibTorch was found; the native trainer
# against LibTorch autograd.
if(TARGET pushgn_trainer)
  pushgn_add_test(trainer_tests
    SOURCES
      trainer/test_native_gradients.cpp
      trainer/test_push_graphs.cpp
      trainer/test_torch_export.cpp
      trainer/test_training.cpp
      trainer/test_backend_parity.cpp
      trainer/training_backends_torch.cpp
    LIBS pushgn_trainer pushgn_native_trainer)
endif()

# The planner's commands and the MuJoCo evaluation.
pushgn_add_test(planner_cli_tests SOURCES planner/test_plan_cli.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(planner_cli_tests pushgn_cli)
pushgn_add_test(estimate_cli_tests SOURCES unit/test_estimate_cli.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(estimate_cli_tests pushgn_cli)
pushgn_add_test(planner_mujoco_tests SOURCES planner/test_evalplan.cpp planner/test_closed_loop_eval.cpp LIBS
                pushgn_planner_tools)
if(TARGET pushgn_bullet_push)  # the second engine of pushgn-bench-bullet (bench/bullet_push.hpp)
  pushgn_add_test(bullet_push_tests SOURCES planner/test_bullet_push.cpp LIBS pushgn_bullet_push)
endif()

if(PUSHGN_FUZZ)
  add_subdirectory(fuzz)
endif()

# MPI (docs/cluster.md): only where the CLI was built with it.
get_property(pushgn_with_mpi GLOBAL PROPERTY PUSHGN_WITH_MPI)
if(pushgn_with_mpi AND MPIEXEC_EXECUTABLE)
  add_test(NAME cluster.mpi_datagen COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster/mpi_datagen.sh $<TARGET_FILE:pushgn_cli>
                                            ${MPIEXEC_EXECUTABLE} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # Under the address sanitizer, leak checking is off for this test: Open MPI keeps allocations past
  # MPI_Finalize in plug-ins it has unloaded by then, which LeakSanitizer cannot attribute (they
  # show as "<unknown module>") and so cannot be suppressed by library. Every other check stays on,
  # and the generator's own leaks are checked by the tests that run it without MPI.
  add_test(NAME cluster.mpi_eval COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster/mpi_eval.sh $<TARGET_FILE:pushgn_cli>
                                         ${MPIEXEC_EXECUTABLE} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  find_program(PUSHGN_TEST_PYTHON NAMES python3)
  if(PUSHGN_TEST_PYTHON)
    add_test(NAME cluster.mpi_evalplan COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster/mpi_evalplan.sh
                                               $<TARGET_FILE:pushgn_cli> ${MPIEXEC_EXECUTABLE} ${PUSHGN_TEST_PYTHON}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(cluster.mpi_evalplan PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  set_tests_properties(cluster.mpi_datagen cluster.mpi_eval PROPERTIES ENVIRONMENT
                       "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
else()
  message(STATUS "MPI not built: the cluster tests are skipped")
endif()
