# Third-party dependencies, all from Debian packages (see scripts/install-deps.sh).
# Each is exposed as an imported target with SYSTEM include directories so that
# -Wall -Wextra -Wpedantic stays about our code.

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(fcl 0.6 REQUIRED)
find_package(yaml-cpp 0.6 REQUIRED)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(fmt 8 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(ompl 1.5 REQUIRED)
find_package(NLopt 2.7 REQUIRED)   # SLSQP, the dense SQP baseline of the benchmarks
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt>=3.11)

# OMPL ships variables, not a target: global/CMakeLists.txt makes auvplan_global_ompl.

# Ipopt's headers come through pkg-config; mark them SYSTEM.
add_library(auvplan_ipopt INTERFACE)
target_include_directories(auvplan_ipopt SYSTEM INTERFACE ${IPOPT_INCLUDE_DIRS})
target_compile_definitions(auvplan_ipopt INTERFACE HAVE_CSTDDEF)
target_link_libraries(auvplan_ipopt INTERFACE PkgConfig::IPOPT)

# FCL's exported target does not mark its includes SYSTEM; wrap it.
add_library(auvplan_fcl INTERFACE)
get_target_property(_fcl_includes fcl INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(auvplan_fcl SYSTEM INTERFACE ${_fcl_includes})
target_link_libraries(auvplan_fcl INTERFACE fcl)

get_target_property(_eigen_includes Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
add_library(auvplan_eigen INTERFACE)
target_include_directories(auvplan_eigen SYSTEM INTERFACE ${_eigen_includes})

message(STATUS "auvplan: OMPL ${OMPL_VERSION}, FCL ${fcl_VERSION}, Ipopt ${IPOPT_VERSION}, yaml-cpp ${yaml-cpp_VERSION}")
