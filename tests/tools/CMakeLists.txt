# Tests of tools/ (figures, Figure 19, the replay page in headless chromium): Python scripts
# run by ctest with a python3 that has numpy, matplotlib and yaml (Debian's, installed by
# scripts/install-deps.sh; or AUVPLAN_PYTHON).
set(AUVPLAN_TEST_PYTHON "" CACHE FILEPATH "python3 with numpy, matplotlib and yaml for the tools tests (empty: find one)")
if(NOT AUVPLAN_TEST_PYTHON)
  set(candidates)
  if(DEFINED ENV{AUVPLAN_PYTHON})
    list(APPEND candidates $ENV{AUVPLAN_PYTHON})
  endif()
  find_program(path_python3 NAMES python3 NO_CACHE)
  list(APPEND candidates /usr/bin/python3 ${path_python3})
  foreach(candidate IN LISTS candidates)
    execute_process(COMMAND ${candidate} -c "import numpy, matplotlib, yaml"
                    RESULT_VARIABLE import_result OUTPUT_QUIET ERROR_QUIET)
    if(import_result EQUAL 0)
      set(test_python ${candidate})
      break()
    endif()
  endforeach()
  if(NOT test_python)
    message(WARNING "auvplan: no python3 with numpy, matplotlib and yaml (scripts/install-deps.sh installs them): "
                    "the tools tests will fail")
    set(test_python /usr/bin/python3)
  endif()
else()
  set(test_python ${AUVPLAN_TEST_PYTHON})
endif()

add_test(NAME Tools.PlotRunAndBench
  COMMAND ${test_python} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_tools.py --source ${PROJECT_SOURCE_DIR})
set_tests_properties(Tools.PlotRunAndBench PROPERTIES TIMEOUT 180)

add_test(NAME Tools.ReplayInHeadlessChromium
  COMMAND ${test_python} ${CMAKE_CURRENT_SOURCE_DIR}/test_replay_browser.py
          --source ${PROJECT_SOURCE_DIR} --auvplan $<TARGET_FILE:auvplan>
          --bundle ${PROJECT_BINARY_DIR}/tools/replay/replay.bundle.js)
# Skipped (77, with the reason) only when chromium is not installed or cannot start.
set_tests_properties(Tools.ReplayInHeadlessChromium PROPERTIES TIMEOUT 240 SKIP_RETURN_CODE 77)
