# pushgn-bench (included from bench/CMakeLists.txt): the model's speed against LibTorch and the
# reference, the FMA peak, and the SuiteSparse aggregation peer. SuiteSparse and LibTorch stay
# out of the runtime library: only this benchmark and the tests link them.
find_path(PUSHGN_CHOLMOD_INCLUDE cholmod.h PATH_SUFFIXES suitesparse)
find_library(PUSHGN_CHOLMOD_LIBRARY cholmod)
find_library(PUSHGN_CXSPARSE_LIBRARY cxsparse)
if(PUSHGN_CHOLMOD_INCLUDE AND PUSHGN_CHOLMOD_LIBRARY AND PUSHGN_CXSPARSE_LIBRARY)
  # Receiver sums through CHOLMOD / CXSparse: the tests' reference and a benchmark peer.
  add_library(pushgn_suitesparse_reference STATIC kernel_suitesparse.cpp)
  target_include_directories(pushgn_suitesparse_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PUSHGN_CHOLMOD_INCLUDE})
  target_link_libraries(pushgn_suitesparse_reference PUBLIC ${PUSHGN_CHOLMOD_LIBRARY} ${PUSHGN_CXSPARSE_LIBRARY})
else()
  message(STATUS "SuiteSparse (CHOLMOD, CXSparse) not found: aggregation reference tests and benchmark rows skipped")
endif()

# Memory estimates and limits of the benchmarks (issue 41): a case that would not fit is skipped.
add_library(pushgn_bench_memory STATIC memory_plan.cpp)
target_include_directories(pushgn_bench_memory PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushgn_bench_memory PUBLIC pushgn)

add_executable(pushgn-bench pushgn_bench.cpp bench_scenes.cpp kernel_peak.cpp)
target_include_directories(pushgn-bench PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)  # forward_flops.hpp
target_link_libraries(pushgn-bench PRIVATE pushgn pushgn_kernels pushgn_bench_memory nlohmann_json::nlohmann_json)
if(TARGET pushgn_suitesparse_reference)
  target_link_libraries(pushgn-bench PRIVATE pushgn_suitesparse_reference)
  target_compile_definitions(pushgn-bench PRIVATE PUSHGN_BENCH_SUITESPARSE=1)
endif()
if(TARGET pushgn_torch_model)
  target_sources(pushgn-bench PRIVATE pushgn_bench_torch.cpp)
  target_link_libraries(pushgn-bench PRIVATE pushgn_torch_model)
  target_compile_definitions(pushgn-bench PRIVATE PUSHGN_BENCH_TORCH=1)
else()
  message(STATUS "pushgn_torch_model not built (no LibTorch): pushgn-bench runs without its LibTorch peer")
endif()

# The oneDNN peer (Debian libdnnl-dev, OpenMP runtime): a benchmark peer only, never linked by the
# runtime library.
# Debian's dnnl package config calls find_package(OpenCL REQUIRED) (its GPU runtime is OpenCL), which
# would stop the configuration on a machine without OpenCL's development files: look for OpenCL
# first and leave the peer out without it.
find_package(OpenCL QUIET)
if(OpenCL_FOUND)
  find_package(dnnl CONFIG QUIET)
endif()
find_package(OpenMP QUIET COMPONENTS CXX)
if(dnnl_FOUND AND OpenMP_CXX_FOUND)
  target_sources(pushgn-bench PRIVATE pushgn_bench_onednn.cpp)
  target_link_libraries(pushgn-bench PRIVATE DNNL::dnnl OpenMP::OpenMP_CXX)
  target_compile_definitions(pushgn-bench PRIVATE PUSHGN_BENCH_ONEDNN=1)
else()
  message(STATUS "oneDNN (libdnnl-dev, with OpenCL's development files) or OpenMP not found: pushgn-bench runs without its oneDNN peer")
endif()

# The accuracy cost of bf16 on recorded pushes (needs the accuracy evaluation library).
if(TARGET pushgn_accuracy)
  add_executable(pushgn-bench-accuracy pushgn_bench_accuracy.cpp)
  target_link_libraries(pushgn-bench-accuracy PRIVATE pushgn_accuracy)
endif()

# Training throughput: the native trainer against LibTorch's autograd (docs/training.md).
add_executable(pushgn-bench-train pushgn_bench_train.cpp kernel_peak.cpp)
target_include_directories(pushgn-bench-train PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)  # forward_flops.hpp
target_link_libraries(pushgn-bench-train PRIVATE pushgn_native_trainer pushgn_bench_memory nlohmann_json::nlohmann_json)
if(TARGET pushgn_torch_model)
  target_link_libraries(pushgn-bench-train PRIVATE pushgn_torch_model)
  target_compile_definitions(pushgn-bench-train PRIVATE PUSHGN_BENCH_TORCH=1)
endif()

# Crowded scenes: prediction and planning per object count, complete graphs against the edge rule
# (docs/performance.md, "Crowded scenes").
add_executable(pushgn-bench-crowded pushgn_bench_crowded.cpp bench_scenes.cpp kernel_peak.cpp)
target_link_libraries(pushgn-bench-crowded PRIVATE pushgn_planner pushgn_kernels pushgn_bench_memory
                                                   nlohmann_json::nlohmann_json)
