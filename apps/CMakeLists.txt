# The `auvplan` command line.
add_executable(auvplan
  main.cpp
  BenchCommand.cpp
  CampaignCommand.cpp
  CheckCommand.cpp
  PlotCommand.cpp
  RunCommand.cpp)
target_compile_definitions(auvplan PRIVATE AUVPLAN_VERSION="${PROJECT_VERSION}" AUVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(auvplan PRIVATE auvplan_campaign auvplan_planners auvplan_bench auvplan_everything CLI11::CLI11 fmt::fmt)
set_target_properties(auvplan PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# `auvplan plot` runs tools/plot_run.py from the source tree and inlines the replay bundle
# that tools/CMakeLists.txt builds.
target_compile_definitions(auvplan PRIVATE AUVPLAN_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools"
                                           AUVPLAN_REPLAY_BUNDLE="${PROJECT_BINARY_DIR}/tools/replay/replay.bundle.js")
