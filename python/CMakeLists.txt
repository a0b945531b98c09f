# The Python module (docs/python.md): pushgn/_pushgn*.so next to pushgn/__init__.py in
# build/python/, importable with PYTHONPATH=build/python. Debian's python3 and pybind11-dev.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)  # Debian's, whose python3-numpy the tests use
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)  # the demo's lean install (scripts/install-deps.sh --planning)
  message(STATUS "Python development files or pybind11 not found (Debian: python3-dev, pybind11-dev): "
                 "the Python module is not built")
  return()
endif()
pybind11_add_module(pushgn_python MODULE src/module.cpp src/scene_bindings.cpp src/predictor_bindings.cpp
                    src/planner_bindings.cpp src/eval_bindings.cpp)
target_link_libraries(pushgn_python PRIVATE pushgn pushgn_planner pushgn_pictures pushgn_accuracy)
set_target_properties(pushgn_python PROPERTIES OUTPUT_NAME _pushgn LIBRARY_OUTPUT_DIRECTORY
                                               ${CMAKE_CURRENT_BINARY_DIR}/pushgn)
# pushgn.evalplan's module: the closed-loop evaluation in MuJoCo, only where the tools are built; a
# module of its own so that importing pushgn never loads MuJoCo.
if(TARGET pushgn_planner_tools)
  pybind11_add_module(pushgn_evalplan MODULE src/evalplan_module.cpp)
  target_link_libraries(pushgn_evalplan PRIVATE pushgn_planner_tools nlohmann_json::nlohmann_json)
  set_target_properties(pushgn_evalplan PROPERTIES OUTPUT_NAME _evalplan LIBRARY_OUTPUT_DIRECTORY
                                                   ${CMAKE_CURRENT_BINARY_DIR}/pushgn)
else()
  message(STATUS "pushgn.evalplan not built (it needs the tools and MuJoCo: PUSHGN_BUILD_TOOLS)")
endif()
configure_file(pushgn/__init__.py ${CMAKE_CURRENT_BINARY_DIR}/pushgn/__init__.py COPYONLY)
configure_file(pushgn/__init__.pyi ${CMAKE_CURRENT_BINARY_DIR}/pushgn/__init__.pyi COPYONLY)
configure_file(pushgn/py.typed ${CMAKE_CURRENT_BINARY_DIR}/pushgn/py.typed COPYONLY)

if(PUSHGN_BUILD_TESTS)
  # pytest over the module of this build, from the source tree (the tests read weights/ and examples/).
  add_test(NAME python.pytest COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # The tests that compare with the CLI are skipped where it was not built (PUSHGN_BUILD_TOOLS=OFF).
  if(TARGET pushgn_cli)
    set_tests_properties(python.pytest PROPERTIES ENVIRONMENT
                         "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PUSHGN_CLI=$<TARGET_FILE:pushgn_cli>")
  else()
    set_tests_properties(python.pytest PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}")
  endif()
endif()
