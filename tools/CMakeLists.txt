# Command-line tools.
add_subdirectory(dataset)
add_subdirectory(datagen)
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

# The planner's commands (plan, render, evalplan), their pictures and the MuJoCo evaluation.
# Pictures of plans (SVG): the planner only, so that the Python module can draw them too.
add_library(pushgn_pictures STATIC planner/plan_picture.cpp planner/svg.cpp)
target_include_directories(pushgn_pictures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushgn_pictures PUBLIC pushgn_planner)
add_library(pushgn_planner_tools STATIC planner/closed_loop_eval.cpp planner/eval_tasks.cpp planner/mujoco_outcome.cpp
            planner/training_physics.cpp)
target_include_directories(pushgn_planner_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushgn_planner_tools PUBLIC pushgn_planner pushgn_pictures pushgn_datagen)
target_sources(pushgn_cli PRIVATE cli/cmd_evalplan.cpp cli/cmd_plan.cpp cli/cmd_render.cpp)
target_link_libraries(pushgn_cli PRIVATE pushgn_planner_tools)

# Accuracy evaluation and the optional LibTorch trainer.
add_subdirectory(trainer)
