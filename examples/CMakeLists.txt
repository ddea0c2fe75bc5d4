# Examples: plugging a user global planner and an OMPL planner allocator in by name.
add_executable(custom_global_planner custom_global_planner.cpp)
target_link_libraries(custom_global_planner PRIVATE auvplan_global auvplan_planners auvplan_scenario auvplan_everything)
target_compile_definitions(custom_global_planner PRIVATE AUVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A whole mission from C++ with a custom global planner.
add_executable(mission_from_code mission_from_code.cpp)
target_link_libraries(mission_from_code PRIVATE auvplan_global auvplan_planners auvplan_sim auvplan_report auvplan_everything)
