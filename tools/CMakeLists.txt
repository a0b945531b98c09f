# The tools' libraries that need no simulator (the dataset, the generator's settings, accuracy
# evaluation, plan pictures: what the Python module and the tests read recorded data and draw plans
# with), then, with PUSHGN_BUILD_TOOLS, the command-line tools, the MuJoCo generator and the trainers.
add_subdirectory(dataset)
add_subdirectory(datagen)  # pushgn_datagen_spec; pushgn_datagen (MuJoCo) with the tools
# Accuracy evaluation (`pushgn eval`, Python's eval); scene_pushers: each recorded scene's pusher
# from the generator settings.
add_library(pushgn_accuracy STATIC trainer/accuracy.cpp trainer/evaluate.cpp trainer/push_source.cpp
            trainer/scene_pushers.cpp)
target_include_directories(pushgn_accuracy PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(pushgn_accuracy PUBLIC pushgn pushgn_dataset pushgn_datagen_spec nlohmann_json::nlohmann_json)
# Pictures of plans (SVG): the planner only, so that the Python module can draw them too.
add_library(pushgn_pictures STATIC planner/plan_picture.cpp planner/svg.cpp)
target_include_directories(pushgn_pictures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushgn_pictures PUBLIC pushgn_planner)
if(NOT PUSHGN_BUILD_TOOLS)
  return()
endif()

# Command-line tools.
add_executable(pushgn_cli
  cli/args.cpp
  cli/cmd_convert.cpp
  cli/cmd_datagen.cpp
  cli/cmd_datastats.cpp
  cli/cmd_eval.cpp
  cli/cmd_info.cpp
  cli/cmd_merge.cpp
  cli/cmd_estimate.cpp
  cli/cmd_predict.cpp
  cli/physics_text.cpp
  cli/cmd_random_weights.cpp
  cli/commands.cpp
  cli/main.cpp
  cli/mpi_world.cpp
  cli/push_spec.cpp
)
set_target_properties(pushgn_cli PROPERTIES OUTPUT_NAME pushgn)
target_link_libraries(pushgn_cli PRIVATE pushgn pushgn_accuracy nlohmann_json::nlohmann_json)
target_link_libraries(pushgn_cli PRIVATE pushgn_datagen pushgn_dataset)
install(TARGETS pushgn_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# MPI (docs/cluster.md): optional; with it `mpirun -np N pushgn datagen ...` splits the work over
# ranks. PUSHGN_MPI=OFF builds without it even where it is installed.
option(PUSHGN_MPI "Build the CLI's MPI support where an MPI is found" ON)
if(PUSHGN_MPI)
  find_package(MPI COMPONENTS C QUIET)
endif()
if(MPI_C_FOUND)
  target_compile_definitions(pushgn_cli PRIVATE PUSHGN_WITH_MPI=1)
  target_link_libraries(pushgn_cli PRIVATE MPI::MPI_C)
  set_property(GLOBAL PROPERTY PUSHGN_WITH_MPI ON)  # for tests/
  message(STATUS "MPI found (MPI ${MPI_C_VERSION}): pushgn datagen runs under mpirun (docs/cluster.md)")
else()
  message(STATUS "MPI not found or PUSHGN_MPI=OFF: pushgn runs in one process only")
endif()

# The planner's commands (plan, render, evalplan) and the MuJoCo evaluation.
add_library(pushgn_planner_tools STATIC planner/closed_loop_eval.cpp planner/eval_tasks.cpp planner/mujoco_outcome.cpp
            planner/training_physics.cpp)
target_include_directories(pushgn_planner_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushgn_planner_tools PUBLIC pushgn_planner pushgn_pictures pushgn_datagen)
target_sources(pushgn_cli PRIVATE cli/cmd_evalplan.cpp cli/cmd_plan.cpp cli/cmd_render.cpp)
target_link_libraries(pushgn_cli PRIVATE pushgn_planner_tools)

# The trainers and the optional LibTorch one.
add_subdirectory(trainer)
