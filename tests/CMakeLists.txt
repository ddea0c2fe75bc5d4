# GoogleTest suites, one executable per library; the tree mirrors the sources.
find_package(GTest REQUIRED)
include(GoogleTest)

# auvplan_add_test_suite(NAME SOURCES a.cpp b.cpp LIBS lib1 lib2)
function(auvplan_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main auvplan_options)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_definitions(${name} PRIVATE AUVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             AUVPLAN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DISCOVERY_TIMEOUT 120
    PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(environment)
add_subdirectory(global)
add_subdirectory(local)
add_subdirectory(mission)
add_subdirectory(apps)
add_subdirectory(tools)
