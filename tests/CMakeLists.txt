# GoogleTest suites, one executable per library; the tree mirrors the sources.
find_package(GTest REQUIRED)
include(GoogleTest)

# auvplan_add_test_suite(NAME SOURCES a.cpp b.cpp LIBS lib1 lib2)
function(auvplan_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main auvplan_everything)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_definitions(${name} PRIVATE AUVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             AUVPLAN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DISCOVERY_TIMEOUT 120
    PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(environment)
add_subdirectory(assets)
add_subdirectory(fish)
add_subdirectory(coverage)
add_subdirectory(dynamics)
add_subdirectory(global)
add_subdirectory(local)
add_subdirectory(baselines)
add_subdirectory(scenario)
add_subdirectory(verify)
add_subdirectory(sim)
add_subdirectory(report)
add_subdirectory(campaign)
add_subdirectory(apps)
add_subdirectory(tools)
add_subdirectory(slurm)
add_subdirectory(python)

# The sources are clang-format clean (.clang-format; Debian 12's clang-format 14, which
# scripts/install-deps.sh installs): `clang-format -i FILE` fixes what this test finds.
find_program(AUVPLAN_CLANG_FORMAT NAMES clang-format clang-format-14)
if(AUVPLAN_CLANG_FORMAT)
  file(GLOB_RECURSE _auvplan_formatted CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/common/*.h
       ${PROJECT_SOURCE_DIR}/environment/*.cpp ${PROJECT_SOURCE_DIR}/environment/*.h
       ${PROJECT_SOURCE_DIR}/assets/*.cpp ${PROJECT_SOURCE_DIR}/assets/*.h
       ${PROJECT_SOURCE_DIR}/fish/*.cpp ${PROJECT_SOURCE_DIR}/fish/*.h
       ${PROJECT_SOURCE_DIR}/coverage/*.cpp ${PROJECT_SOURCE_DIR}/coverage/*.h
       ${PROJECT_SOURCE_DIR}/global/*.cpp ${PROJECT_SOURCE_DIR}/global/*.h
       ${PROJECT_SOURCE_DIR}/local/*.cpp ${PROJECT_SOURCE_DIR}/local/*.h
       ${PROJECT_SOURCE_DIR}/baselines/*.cpp ${PROJECT_SOURCE_DIR}/baselines/*.h
       ${PROJECT_SOURCE_DIR}/planners/*.cpp ${PROJECT_SOURCE_DIR}/planners/*.h
       ${PROJECT_SOURCE_DIR}/scenario/*.cpp ${PROJECT_SOURCE_DIR}/scenario/*.h
       ${PROJECT_SOURCE_DIR}/verify/*.cpp ${PROJECT_SOURCE_DIR}/verify/*.h
       ${PROJECT_SOURCE_DIR}/sim/*.cpp ${PROJECT_SOURCE_DIR}/sim/*.h
       ${PROJECT_SOURCE_DIR}/report/*.cpp ${PROJECT_SOURCE_DIR}/report/*.h
       ${PROJECT_SOURCE_DIR}/campaign/*.cpp ${PROJECT_SOURCE_DIR}/campaign/*.h
       ${PROJECT_SOURCE_DIR}/apps/*.cpp ${PROJECT_SOURCE_DIR}/apps/*.h
       ${PROJECT_SOURCE_DIR}/bench/*.cpp ${PROJECT_SOURCE_DIR}/bench/*.h
       ${PROJECT_SOURCE_DIR}/examples/*.cpp ${PROJECT_SOURCE_DIR}/examples/*.h
       ${PROJECT_SOURCE_DIR}/python/*.cpp ${PROJECT_SOURCE_DIR}/python/*.h
       ${PROJECT_SOURCE_DIR}/tests/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.h)
  add_test(NAME Style.ClangFormat
           COMMAND ${AUVPLAN_CLANG_FORMAT} --dry-run --Werror ${_auvplan_formatted}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
else()
  message(WARNING "auvplan: clang-format not found: the Style.ClangFormat test is not added "
                  "(scripts/install-deps.sh installs it)")
endif()
