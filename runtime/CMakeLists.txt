# The runtime library: public API, geometry, graphs, weight format, model execution.
configure_file(include/pushgn/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/pushgn/version.hpp @ONLY)

# The runtime's JSON fields, JSON positions and whole-file reads (src/io): private helpers that the
# planner's readers and writers use too. Each shared library holds its own hidden copy, so that
# neither exports them; a static planner uses the runtime's.
add_library(pushgn_io OBJECT src/io/json_fields.cpp src/io/json_locator.cpp src/io/whole_file.cpp)
target_include_directories(pushgn_io PRIVATE include ${CMAKE_CURRENT_BINARY_DIR}/include src)
target_link_libraries(pushgn_io PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

add_library(pushgn
  $<TARGET_OBJECTS:pushgn_io>
  src/api/c_api.cpp
  src/api/predictor.cpp
  src/estimate/material_estimator.cpp
  src/exec/batch_plan.cpp
  src/exec/chunk_workspace.cpp
  src/exec/dense.cpp
  src/exec/executor.cpp
  src/exec/pack_cache.cpp
  src/exec/forward_chunk.cpp
  src/exec/forward_flops.cpp
  src/exec/packed_model.cpp
  src/exec/predictor_options.cpp
  src/exec/task_runner.cpp
  src/geometry/box_axes.cpp
  src/geometry/frame.cpp
  src/geometry/shape.cpp
  src/graph/graph_batch.cpp
  src/graph/interaction_edges.cpp
  src/io/push_record_json.cpp
  src/io/scene_json.cpp
  src/io/validate.cpp
  src/model/architecture.cpp
  src/model/node_inputs.cpp
  src/model/reference_forward.cpp
  src/model/wiring.cpp
  src/weights/crc32.cpp
  src/weights/model_params.cpp
  src/weights/pgnw_descriptor.cpp
  src/weights/pgnw_layout.cpp
  src/weights/pgnw_reader.cpp
  src/weights/pgnw_writer.cpp
  src/weights/random_params.cpp
  src/weights/trained_objects.cpp
)
add_library(pushgn::pushgn ALIAS pushgn)
target_include_directories(pushgn
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Header-only and private: not part of the installed interface.
target_link_libraries(pushgn PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
# The SIMD kernels: private; installed alongside (a static library's private dependency).
target_link_libraries(pushgn PRIVATE pushgn_kernels)
target_compile_features(pushgn PUBLIC cxx_std_20)
set_target_properties(pushgn PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

install(TARGETS pushgn EXPORT pushgnTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/pushgn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/pushgn/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pushgn)

# The planner (docs/planner.md): relations, Embree pre-filters, sampling and beam search. Its
# own library, so that prediction-only programs link neither it nor Embree.
find_package(embree 3 REQUIRED)
add_library(pushgn_planner
  src/planner/c_api_planner.cpp
  src/planner/collision_world.cpp
  src/planner/goal_parser.cpp
  src/planner/noisy_copies.cpp
  src/planner/obj_mesh.cpp
  src/planner/observation_filter.cpp
  src/planner/oriented_box.cpp
  src/planner/outcome_model.cpp
  src/planner/plan_json.cpp
  src/planner/planner.cpp
  src/planner/planning_scene_json.cpp
  src/planner/prefilter.cpp
  src/planner/push_start.cpp
  src/planner/relations.cpp
  src/planner/sampler.cpp
  src/planner/scoring.cpp
  src/planner/search.cpp
  src/planner/trajectory.cpp
)
add_library(pushgn::planner ALIAS pushgn_planner)
target_include_directories(pushgn_planner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pushgn_planner PUBLIC pushgn
                      PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> embree)
set_target_properties(pushgn_planner PROPERTIES EXPORT_NAME planner VERSION ${PROJECT_VERSION}
                                                SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
install(TARGETS pushgn_planner EXPORT pushgnTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# The shared libraries export the public ABI only (docs/architecture.md, "Exports"): everything is
# compiled hidden and the public headers declare their names default; the SIMD kernels, a static
# archive inside libpushgn.so, are kept out of its interface. tests/unit/test_exports.cpp checks
# the exported names.
set_target_properties(pushgn_io pushgn pushgn_planner PROPERTIES CXX_VISIBILITY_PRESET hidden)
if(BUILD_SHARED_LIBS)
  target_sources(pushgn_planner PRIVATE $<TARGET_OBJECTS:pushgn_io>)
  target_link_options(pushgn PRIVATE "LINKER:--exclude-libs,ALL")
endif()

# pkg-config files for builds without CMake; relocatable (paths from the .pc file's own place).
file(RELATIVE_PATH PUSHGN_PC_UP /root/${CMAKE_INSTALL_LIBDIR}/pkgconfig /root)  # ../.. for lib/
foreach(pc pushgn pushgn-planner)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/${pc}.pc.in ${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
