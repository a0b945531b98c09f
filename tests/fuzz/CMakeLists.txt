# libFuzzer targets (clang only): scripts/fuzz.sh builds and runs them.
foreach(target fuzz_weights fuzz_json fuzz_planning)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE pushgn pushgn_planner)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
# The dataset reader.
add_executable(fuzz_dataset fuzz_dataset.cpp)
target_link_libraries(fuzz_dataset PRIVATE pushgn_dataset)
target_compile_options(fuzz_dataset PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_dataset PRIVATE -fsanitize=fuzzer,address,undefined)
target_compile_options(pushgn_dataset PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
# The native trainer's checkpoint reader.
add_executable(fuzz_checkpoint fuzz_checkpoint.cpp)
target_link_libraries(fuzz_checkpoint PRIVATE pushgn_native_trainer)
target_compile_options(fuzz_checkpoint PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_checkpoint PRIVATE -fsanitize=fuzzer,address,undefined)
target_compile_options(pushgn_native_trainer PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
# The libraries themselves are instrumented for coverage so the fuzzer sees inside the readers.
target_compile_options(pushgn PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
target_compile_options(pushgn_planner PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
