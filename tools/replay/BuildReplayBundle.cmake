# Build step of the replay bundle (called by tools/CMakeLists.txt):
#   cmake -DNPM=... -DSOURCE_DIR=tools/replay -DWORK_DIR=BUILD/tools/replay -DBUNDLE=... -P this
#
# 1. `npm ci` of the pinned package-lock.json into WORK_DIR/node_modules, skipped when the
#    lock file installed there is the same (npm ci deletes and re-installs everything);
# 2. esbuild (from the same lock file) bundles src/replay.js with three.js into BUNDLE.
# A failure is reported clearly and leaves no BUNDLE, so the next build tries again; it does
# not fail the build (the figures do not need the replay).
cmake_minimum_required(VERSION 3.22)

set(lock ${SOURCE_DIR}/package-lock.json)
set(installed_lock ${WORK_DIR}/node_modules/.auvplan-package-lock.json)
file(MAKE_DIRECTORY ${WORK_DIR})
file(REMOVE ${BUNDLE})

function(replay_give_up what)
  message(WARNING "auvplan replay: ${what}\n"
                  "The 3-D replay page cannot be written until this works (`auvplan plot` says so); the "
                  "figures are not affected. The next build tries again.")
  return()
endfunction()

set(need_install TRUE)
if(EXISTS ${installed_lock})
  file(SHA256 ${lock} lock_hash)
  file(SHA256 ${installed_lock} installed_hash)
  if(lock_hash STREQUAL installed_hash AND EXISTS ${WORK_DIR}/node_modules/esbuild/bin/esbuild)
    set(need_install FALSE)
  endif()
endif()

if(need_install)
  configure_file(${SOURCE_DIR}/package.json ${WORK_DIR}/package.json COPYONLY)
  configure_file(${lock} ${WORK_DIR}/package-lock.json COPYONLY)
  message(STATUS "replay: npm ci (three.js, esbuild) into ${WORK_DIR}/node_modules")
  execute_process(
    COMMAND ${NPM} ci --no-audit --no-fund --ignore-scripts --loglevel=error
            --fetch-retries=2 --fetch-timeout=60000
    WORKING_DIRECTORY ${WORK_DIR}
    RESULT_VARIABLE npm_result
    OUTPUT_VARIABLE npm_output
    ERROR_VARIABLE npm_output
    TIMEOUT 600)
  if(NOT npm_result EQUAL 0)
    replay_give_up("`npm ci` in ${WORK_DIR} failed (${npm_result}):\n${npm_output}")
    return()
  endif()
  configure_file(${lock} ${installed_lock} COPYONLY)
endif()

# esbuild's package runs its platform binary (@esbuild/<platform>, an optional dependency in
# the lock file) through node, so its install script is not needed. NODE_PATH lets it find
# three.js in WORK_DIR/node_modules for the script in the source tree.
find_program(NODE node)
if(NOT NODE)
  replay_give_up("node not found (npm is there but node is not on PATH)")
  return()
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${WORK_DIR}/node_modules
          ${NODE} ${WORK_DIR}/node_modules/esbuild/bin/esbuild ${SOURCE_DIR}/src/replay.js
          --bundle --format=iife --minify --target=es2020 --legal-comments=eof --log-level=warning
          --outfile=${BUNDLE}.tmp
  WORKING_DIRECTORY ${WORK_DIR}
  RESULT_VARIABLE esbuild_result
  OUTPUT_VARIABLE esbuild_output
  ERROR_VARIABLE esbuild_output
  TIMEOUT 120)
if(NOT esbuild_result EQUAL 0)
  replay_give_up("esbuild failed (${esbuild_result}):\n${esbuild_output}")
  return()
endif()
file(RENAME ${BUNDLE}.tmp ${BUNDLE})
message(STATUS "replay: ${BUNDLE}")
