# Test suite: GoogleTest executables registered with CTest.
find_package(GTest REQUIRED)
include(GoogleTest)

# pushgn_add_test(NAME SOURCES... [LIBS libs...]): one GoogleTest executable; its tests run
# from the source tree so they can read tests/data.
function(pushgn_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE pushgn GTest::gtest GTest::gtest_main ${ARG_LIBS})
  # Tests may look inside the runtime (its private headers) to check internals.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "PUSHGN_CLI=$<TARGET_FILE:pushgn_cli>")
endfunction()

pushgn_add_test(runtime_tests
  SOURCES
    unit/test_geometry.cpp
    unit/test_graph.cpp
    unit/test_weights.cpp
    unit/test_reference_forward.cpp
    unit/test_predictor.cpp
    unit/test_json.cpp
    unit/test_c_api.cpp
  LIBS Eigen3::Eigen nlohmann_json::nlohmann_json)

pushgn_add_test(cli_tests SOURCES unit/test_cli.cpp)
add_dependencies(cli_tests pushgn_cli)

# The push dataset format and tools, and the MuJoCo data generator (tests/datagen/).
pushgn_add_test(dataset_tests
  SOURCES
    datagen/test_dataset_format.cpp
  LIBS pushgn_dataset)

if(PUSHGN_FUZZ)
  add_subdirectory(fuzz)
endif()
