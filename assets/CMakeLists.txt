# auvplan::assets: reading obstacle geometry from files: triangle meshes (STL, OBJ, PLY, via
# assimp) and OctoMap sonar maps (.bt, via liboctomap). Knows files; the shapes and their
# queries live in auvplan::environment.
find_package(assimp 5 REQUIRED)
find_package(octomap 1.9 REQUIRED)

add_library(auvplan_assets
  FarmMeshes.cpp
  MeshImport.cpp
  OctoMapImport.cpp)
add_library(auvplan::assets ALIAS auvplan_assets)
auvplan_layout(auvplan_assets PRIVATE common environment assets)
target_include_directories(auvplan_assets SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(auvplan_assets
  PUBLIC auvplan_environment
  PRIVATE assimp::assimp ${OCTOMAP_LIBRARIES})

# The project's own farm geometry (scripts/make-farm-assets.sh writes scenarios/assets/ with it).
add_executable(auvplan-make-assets make_farm_assets.cpp)
target_link_libraries(auvplan-make-assets PRIVATE auvplan_assets auvplan_everything)
set_target_properties(auvplan-make-assets PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
