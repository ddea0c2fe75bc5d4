# Figures and replay of a run (tools/plot_run.py, tools/make_replay.py; `auvplan plot`).
#
# The replay page inlines three.js, which comes from the npm registry at build time:
# tools/replay/package.json and package-lock.json pin it; `npm ci` installs it into
# BUILD/tools/replay/node_modules (never into the source tree) and esbuild bundles
# tools/replay/src/replay.js with three.js and OrbitControls into
# BUILD/tools/replay/replay.bundle.js. This runs once (again only when the lock file or the
# replay script changes). Without npm, or when the registry cannot be reached, the build
# goes on with a warning and `auvplan plot` says that the replay cannot be written.
option(AUVPLAN_BUILD_REPLAY "Fetch three.js from the npm registry and bundle the 3-D replay page" ON)

set(AUVPLAN_REPLAY_WORK_DIR ${CMAKE_CURRENT_BINARY_DIR}/replay)
set(AUVPLAN_REPLAY_BUNDLE ${AUVPLAN_REPLAY_WORK_DIR}/replay.bundle.js)

if(AUVPLAN_BUILD_REPLAY)
  find_program(AUVPLAN_NPM npm)
  if(AUVPLAN_NPM)
    set(replay_sources
      ${CMAKE_CURRENT_SOURCE_DIR}/replay/package.json
      ${CMAKE_CURRENT_SOURCE_DIR}/replay/package-lock.json
      ${CMAKE_CURRENT_SOURCE_DIR}/replay/src/replay.js
      ${CMAKE_CURRENT_SOURCE_DIR}/replay/BuildReplayBundle.cmake)
    add_custom_command(
      OUTPUT ${AUVPLAN_REPLAY_BUNDLE}
      COMMAND ${CMAKE_COMMAND}
              -DNPM=${AUVPLAN_NPM}
              -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/replay
              -DWORK_DIR=${AUVPLAN_REPLAY_WORK_DIR}
              -DBUNDLE=${AUVPLAN_REPLAY_BUNDLE}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/replay/BuildReplayBundle.cmake
      DEPENDS ${replay_sources}
      COMMENT "replay: three.js from the npm registry (npm ci) and bundle"
      VERBATIM)
    add_custom_target(auvplan_replay_bundle ALL DEPENDS ${AUVPLAN_REPLAY_BUNDLE})
  else()
    message(WARNING "auvplan: npm not found: the 3-D replay (replay.html) will not be built; "
                    "install npm or configure with -DAUVPLAN_BUILD_REPLAY=OFF")
  endif()
endif()
