# SIMD kernels and the batched executor: against plain loops, the reference forward pass and
# SuiteSparse; steady-state allocation in a binary of its own (it replaces operator new).
set(kernel_test_sources test_cpu_features.cpp test_gemm_kernels.cpp test_u8s8_gemm.cpp test_row_kernels.cpp test_fast_forward.cpp test_thread_pool.cpp)
set(kernel_test_libs pushgn_kernels)
if(TARGET pushgn_suitesparse_reference)
  list(APPEND kernel_test_sources test_aggregation_suitesparse.cpp)
  list(APPEND kernel_test_libs pushgn_suitesparse_reference)
endif()
pushgn_add_test(kernel_tests SOURCES ${kernel_test_sources} LIBS ${kernel_test_libs})
pushgn_add_test(kernel_allocation_tests SOURCES test_no_allocation.cpp LIBS pushgn_kernels)
