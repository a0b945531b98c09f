# The kernel library: SIMD micro-kernels and their run-time dispatch. Each ISA file is compiled
# with its own target flags, so one binary runs on any x86-64 and picks its kernels by CPUID;
# elsewhere only the portable kernels are built.
add_library(pushgn_kernels STATIC
  src/dispatch/cpu_features.cpp
  src/dispatch/isa.cpp
  src/dispatch/table.cpp
  src/pack/pack.cpp
  src/threads/thread_pool.cpp
  src/f32-gemm/f32-gemm-4x8-scalar.cpp
  src/f32-gemm-tn/f32-gemm-tn-4x8-scalar.cpp
  src/bf16-gemm/bf16-gemm-4x8-scalar.cpp
  src/u8s8-gemm/u8s8-gemm-4x8-scalar.cpp
  src/f32-u8-quant/f32-u8-quant-scalar.cpp
  src/f32-segsum/f32-segsum-scalar.cpp
  src/f32-gather-add/f32-gather-add-scalar.cpp
  src/f32-vadd/f32-vadd-scalar.cpp
  src/f32-vadd-u8-quant/f32-vadd-u8-quant-scalar.cpp
  src/f32-bf16-cvt/f32-bf16-cvt-scalar.cpp
)
add_library(pushgn::kernels ALIAS pushgn_kernels)
target_include_directories(pushgn_kernels PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(pushgn_kernels PUBLIC cxx_std_20)

set(PUSHGN_KERNELS_X86 OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(PUSHGN_KERNELS_X86 ON)
endif()

# pushgn_kernel_sources(FLAGS file...): ISA files and the target flags each is compiled with.
function(pushgn_kernel_sources flags)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's intrinsic headers self-initialise _mm512_undefined_ps(), a false maybe-uninitialized.
    list(APPEND flags -Wno-maybe-uninitialized)
  endif()
  target_sources(pushgn_kernels PRIVATE ${ARGN})
  set_source_files_properties(${ARGN} TARGET_DIRECTORY pushgn_kernels PROPERTIES COMPILE_OPTIONS "${flags}")
endfunction()

if(PUSHGN_KERNELS_X86)
  target_compile_definitions(pushgn_kernels PUBLIC PUSHGN_KERNELS_X86=1)
  pushgn_kernel_sources("-mavx2;-mfma"
    src/f32-gemm/f32-gemm-6x16-avx2-fma.cpp
    src/f32-gemm-tn/f32-gemm-tn-6x16-avx2-fma.cpp
    src/f32-segsum/f32-segsum-avx2.cpp
    src/f32-gather-add/f32-gather-add-avx2.cpp
    src/f32-vadd/f32-vadd-avx2.cpp)
  pushgn_kernel_sources("-mavx512f;-mfma"
    src/f32-gemm/f32-gemm-1x128-avx512f.cpp
    src/f32-gemm/f32-gemm-8x32-avx512f.cpp
    src/f32-gemm-tn/f32-gemm-tn-8x32-avx512f.cpp
    src/f32-segsum/f32-segsum-avx512f.cpp
    src/f32-gather-add/f32-gather-add-avx512f.cpp
    src/f32-vadd/f32-vadd-avx512f.cpp)
  pushgn_kernel_sources("-mavx512f;-mavx512bw;-mavx512vl;-mavx512bf16;-mfma"
    src/bf16-gemm/bf16-gemm-1x128-avx512bf16.cpp
    src/bf16-gemm/bf16-gemm-8x32-avx512bf16.cpp
    src/f32-bf16-cvt/f32-bf16-cvt-avx512bf16.cpp)
  pushgn_kernel_sources("-mavx512f;-mavx512bw;-mavx512vl;-mfma"
    src/f32-u8-quant/f32-u8-quant-avx512bw.cpp
    src/f32-vadd-u8-quant/f32-vadd-u8-quant-avx512bw.cpp)
  pushgn_kernel_sources("-mavx512f;-mavx512bw;-mavx512vl;-mavx512vnni;-mfma"
    src/u8s8-gemm/u8s8-gemm-8x32-avx512vnni.cpp)
else()
  target_compile_definitions(pushgn_kernels PUBLIC PUSHGN_KERNELS_X86=0)
endif()

# Installed only because the static runtime library links it; its headers stay private.
install(TARGETS pushgn_kernels EXPORT pushgnTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
