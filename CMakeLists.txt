cmake_minimum_required(VERSION 3.25)
project(pushgn VERSION 0.3.0 DESCRIPTION "Predict and plan pushes with a learned graph network" LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(PUSHGN_WERROR "Treat warnings as errors (CI)" OFF)
set(PUSHGN_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(PUSHGN_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(PUSHGN_BUILD_TOOLS "Build the command-line tools, data generator, trainers and benchmarks (MuJoCo, LibTorch)" ON)
option(PUSHGN_BUILD_TESTS "Build the test suite (without the tools: the kernel, runtime, planner and Python tests)" ON)
option(PUSHGN_BUILD_PYTHON "Build the Python module (pybind11, NumPy; docs/python.md)" ON)
option(BUILD_SHARED_LIBS "Build libpushgn and libpushgn_planner as shared libraries" OFF)

add_compile_options(-Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports false -Wrestrict positives inside std::string concatenation (GCC bug 105329).
  add_compile_options(-Wno-restrict)
endif()
if(PUSHGN_WERROR)
  add_compile_options(-Werror)
endif()
if(PUSHGN_SANITIZE)
  add_compile_options(-fsanitize=${PUSHGN_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${PUSHGN_SANITIZE})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)

include(GNUInstallDirs)
add_subdirectory(kernels)
add_subdirectory(runtime)
# tools/ always gives the libraries that read recorded data and draw plans (no MuJoCo: the Python
# module and the tests use them); its commands, generator and trainers need PUSHGN_BUILD_TOOLS.
add_subdirectory(tools)
if(PUSHGN_BUILD_TOOLS)
  add_subdirectory(bench)
endif()
if(PUSHGN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PUSHGN_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Package config so robot software can find_package(pushgn).
include(CMakePackageConfigHelpers)
install(EXPORT pushgnTargets NAMESPACE pushgn:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pushgn)
configure_package_config_file(cmake/pushgnConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/pushgnConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pushgn)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pushgnConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pushgnConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/pushgnConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pushgn)
