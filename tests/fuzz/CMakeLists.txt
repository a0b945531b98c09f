# libFuzzer targets (clang only): scripts/fuzz.sh builds and runs them.
foreach(target fuzz_weights fuzz_json)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE pushgn)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
# The library itself is instrumented for coverage so the fuzzer sees inside the loader.
target_compile_options(pushgn PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
