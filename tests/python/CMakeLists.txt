# Tests of the Python module (python/): pytest (Debian's python3-pytest) with the module from
# build/python on PYTHONPATH, run by the python3 the module is built for; and the example
# script examples/python_mission.py.
if(NOT AUVPLAN_PYTHON_MODULE)
  return()
endif()
execute_process(COMMAND ${AUVPLAN_PYTHON_INTERPRETER} -c "import pytest, numpy"
                RESULT_VARIABLE _auvplan_pytest OUTPUT_QUIET ERROR_QUIET)
if(NOT _auvplan_pytest EQUAL 0)
  message(WARNING "auvplan: ${AUVPLAN_PYTHON_INTERPRETER} has no pytest or numpy (python3-pytest, python3-numpy; "
                  "scripts/install-deps.sh installs them): the Python tests will fail")
endif()
set(_auvplan_python_env
  PYTHONPATH=${PROJECT_BINARY_DIR}/python
  PYTHONDONTWRITEBYTECODE=1
  AUVPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR})

add_test(NAME Python.Module
  COMMAND ${AUVPLAN_PYTHON_INTERPRETER} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(Python.Module PROPERTIES ENVIRONMENT "${_auvplan_python_env}" TIMEOUT 300)

add_test(NAME Python.Example
  COMMAND ${AUVPLAN_PYTHON_INTERPRETER} ${PROJECT_SOURCE_DIR}/examples/python_mission.py
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(Python.Example PROPERTIES ENVIRONMENT "${_auvplan_python_env}" TIMEOUT 300)
