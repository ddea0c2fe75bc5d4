# The `auvplan` Python module (pybind11): run a mission, check a scenario, register a global
# planner written in Python, query a world's clearance. Built into build/python/, so that
# `PYTHONPATH=build/python python3 -c "import auvplan"` finds it (README, "Python").
#
# It is built against Debian's python3 (python3-dev, pybind11-dev; scripts/install-deps.sh),
# the interpreter whose numpy and pytest the tests use: /usr/bin/python3 unless
# AUVPLAN_PYTHON_EXECUTABLE says otherwise (a pyenv or venv python3 first on PATH may lack
# numpy). Not built under the sanitizers (a module cannot bring ASan into a python3 that was
# started without it) or AUVPLAN_BUILD_PYTHON=OFF.
set(AUVPLAN_PYTHON_EXECUTABLE "" CACHE FILEPATH "python3 the module is built for (empty: /usr/bin/python3, else the first python3)")
if(AUVPLAN_PYTHON_EXECUTABLE)
  set(Python3_EXECUTABLE ${AUVPLAN_PYTHON_EXECUTABLE})
elseif(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(WARNING "auvplan: python3-dev or pybind11-dev missing (scripts/install-deps.sh installs them): "
                  "the Python module is not built")
  set(AUVPLAN_PYTHON_MODULE OFF PARENT_SCOPE)
  return()
endif()
set(AUVPLAN_PYTHON_MODULE ON PARENT_SCOPE)
set(AUVPLAN_PYTHON_INTERPRETER ${Python3_EXECUTABLE} PARENT_SCOPE)
message(STATUS "auvplan: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

pybind11_add_module(auvplan_python MODULE NO_EXTRAS
  Module.cpp
  Convert.h
  PythonPlanner.cpp
  PythonPlanner.h
  ScenarioInput.cpp
  ScenarioInput.h)
# NO_EXTRAS: no LTO (the libraries are not built for it). The headers of pybind11 and Python
# come through imported targets, hence SYSTEM: the warnings are about our code.
auvplan_layout(auvplan_python PRIVATE ${AUVPLAN_LIBRARY_FOLDERS} python)
target_link_libraries(auvplan_python PRIVATE auvplan_report auvplan_sim auvplan_scenario auvplan_planners
                                             auvplan_global auvplan_environment auvplan_options yaml-cpp fmt::fmt)
target_compile_definitions(auvplan_python PRIVATE AUVPLAN_VERSION="${PROJECT_VERSION}")
set_target_properties(auvplan_python PROPERTIES
  OUTPUT_NAME auvplan
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
