# libFuzzer targets (AUVPLAN_FUZZ=ON with clang; the whole build is instrumented with ASan and
# UBSan, see the root CMakeLists.txt). scripts/fuzz.sh builds and runs them.
add_executable(scenario_loader_fuzzer ScenarioLoaderFuzzer.cpp)
target_link_libraries(scenario_loader_fuzzer PRIVATE auvplan_scenario auvplan_everything)
target_link_options(scenario_loader_fuzzer PRIVATE -fsanitize=fuzzer)
