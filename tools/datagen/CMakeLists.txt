# The push data generator (docs/datagen.md): its settings without a simulator, and (with the tools)
# the MuJoCo generator that `pushgn datagen`, `pushgn merge`, bench/ and tests/datagen/ use.
# pushgn_datagen_spec: what a generation's settings determine without simulating (validation, the
# metadata reader, scene and push sampling, the per-scene physics draws), so that readers of
# recorded data (evaluation, Python) need no MuJoCo.
add_library(pushgn_datagen_spec STATIC
  config.cpp
  planar.cpp
  recorded_physics.cpp
  sampling.cpp
)
target_include_directories(pushgn_datagen_spec PUBLIC ${PROJECT_SOURCE_DIR}/tools)  # "datagen/config.hpp"
target_link_libraries(pushgn_datagen_spec PUBLIC pushgn_dataset PRIVATE nlohmann_json::nlohmann_json)
if(NOT PUSHGN_BUILD_TOOLS)  # the simulator below only with the tools
  return()
endif()
find_package(mujoco 2.2 REQUIRED)
# Debian's libmujoco-dev 2.2.2 exports /usr/include/libqhull_r/ as an include directory although
# no public MuJoCo header needs it and the package does not depend on libqhull-dev; CMake
# rejects a missing directory, so keep only the ones that exist.
get_target_property(_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(_mujoco_existing_includes "")
foreach(_dir IN LISTS _mujoco_includes)
  if(EXISTS "${_dir}")
    list(APPEND _mujoco_existing_includes "${_dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mujoco_existing_includes}")
find_package(Threads REQUIRED)
# pushgn_datagen: the MuJoCo simulation and the generation around it.
add_library(pushgn_datagen STATIC
  cylinder_contacts.cpp
  generate.cpp
  merge.cpp
  metadata.cpp
  push_simulator.cpp
  scene_generator.cpp
  scene_model.cpp
)
target_include_directories(pushgn_datagen PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(pushgn_datagen PUBLIC pushgn_datagen_spec pushgn_dataset mujoco::mujoco Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
