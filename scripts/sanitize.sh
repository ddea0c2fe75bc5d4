#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer.
#
#   scripts/sanitize.sh [CTEST ARGS...]     e.g. scripts/sanitize.sh -R Mission
#
# Installs missing packages (as scripts/bootstrap does), configures a build like the `asan`
# preset (RelWithDebInfo, AUVPLAN_SANITIZE=ON) in $BUILD_DIR (default build-asan), builds it and
# runs every test with ctest: any sanitizer report fails its test (halt_on_error, leaks
# included; scripts/lsan-suppressions.txt lists the third-party leaks that are not ours).
# Prints how long the build and the tests took.
#
# Environment: BUILD_DIR (default build-asan), JOBS (default nproc), AUVPLAN_CMAKE_ARGS.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build-asan}
JOBS=${JOBS:-$(nproc)}

"$ROOT/scripts/install-deps.sh"
started=$(date +%s)
generator=()
if [[ ! -f "$BUILD_DIR/CMakeCache.txt" ]] && command -v ninja >/dev/null 2>&1; then
  generator=(-G Ninja)
fi
# shellcheck disable=SC2086
cmake -S "$ROOT" -B "$BUILD_DIR" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAUVPLAN_SANITIZE=ON \
  ${AUVPLAN_CMAKE_ARGS:-}
cmake --build "$BUILD_DIR" --parallel "$JOBS"
built=$(date +%s)

cd "$BUILD_DIR"
status=0
ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1} \
LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$ROOT/scripts/lsan-suppressions.txt:print_suppressions=0} \
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
  ctest --output-on-failure --parallel "$JOBS" "$@" || status=$?
finished=$(date +%s)

echo "sanitize.sh: build $((built - started)) s, tests $((finished - built)) s (ASan + UBSan, $JOBS jobs, $BUILD_DIR)"
exit "$status"
