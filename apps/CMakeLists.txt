# The `auvplan` command line.
add_executable(auvplan
  main.cpp
  BenchCommand.cpp
  CheckCommand.cpp
  RunCommand.cpp)
target_compile_definitions(auvplan PRIVATE AUVPLAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(auvplan PRIVATE auvplan_mission auvplan_bench CLI11::CLI11 fmt::fmt)
set_target_properties(auvplan PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
