# The trainers: the native one (no Torch) and the LibTorch one (optional). pushgn_accuracy, which
# validation uses, is built by tools/CMakeLists.txt with the libraries that need no simulator.

# Training data in memory: push graphs, batching, normalisation statistics (no Torch).
add_library(pushgn_train_data STATIC push_graphs.cpp)
target_include_directories(pushgn_train_data PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(pushgn_train_data PUBLIC pushgn)

# The training loop of pushgn-train over a TrainingBackend: data, schedule, validation on the
# exported model, keep-best export (no Torch).
add_library(pushgn_train_loop STATIC trainer.cpp)
target_link_libraries(pushgn_train_loop PUBLIC pushgn_train_data pushgn_accuracy nlohmann_json::nlohmann_json)

# The native training backend: the network's forward and backward on pushgn's kernels, Adam, .pgnc
# checkpoints. No Torch: it builds (and trains) on any machine the runtime builds on.
add_library(pushgn_native_trainer STATIC native/network.cpp native/core_steps.cpp native/mlp_tape.cpp
            native/eigen_dense.cpp native/kernel_dense.cpp
            native/adam.cpp native/checkpoint.cpp native/native_backend.cpp)
target_include_directories(pushgn_native_trainer PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(pushgn_native_trainer PUBLIC pushgn_train_loop pushgn_kernels PRIVATE Eigen3::Eigen)

# pushgn-train: the native backend always, the LibTorch one where LibTorch is found (below).
add_executable(pushgn_train train_main.cpp ${PROJECT_SOURCE_DIR}/tools/cli/args.cpp)
target_include_directories(pushgn_train PRIVATE ${PROJECT_SOURCE_DIR}/tools/cli)
target_link_libraries(pushgn_train PRIVATE pushgn_native_trainer)
set_target_properties(pushgn_train PROPERTIES OUTPUT_NAME pushgn-train)

# The trainer is built whenever LibTorch is found (Debian: libtorch-dev). The runtime never links it.
# GLOBAL: the tests (a sibling directory) link the imported torch targets too.
find_package(Torch QUIET GLOBAL PATHS /usr/lib/x86_64-linux-gnu/cmake/Torch)
if(NOT Torch_FOUND)
  message(STATUS "LibTorch not found: pushgn-train is built with the native backend only")
  return()
endif()
message(STATUS "LibTorch ${Torch_VERSION}: pushgn-train gets the LibTorch backend too")

# The torch module of docs/model.md and its export to / import from ModelParams; also the
# LibTorch benchmark peer (FoldedGraphNetwork).
add_library(pushgn_torch_model STATIC torch_model.cpp)
target_include_directories(pushgn_torch_model PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(pushgn_torch_model PUBLIC pushgn ${TORCH_LIBRARIES})

# The LibTorch training backend (the oracle of the native one).
add_library(pushgn_trainer STATIC torch_backend.cpp)
target_link_libraries(pushgn_trainer PUBLIC pushgn_torch_model pushgn_train_loop)

target_link_libraries(pushgn_train PRIVATE pushgn_trainer)
target_compile_definitions(pushgn_train PRIVATE PUSHGN_HAVE_TORCH=1)
