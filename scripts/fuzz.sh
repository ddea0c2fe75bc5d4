#!/usr/bin/env bash
# Fuzz the scenario loader with libFuzzer for a bounded time.
#
#   scripts/fuzz.sh [SECONDS]      default 120
#
# Builds tests/fuzz/scenario_loader_fuzzer with clang, libFuzzer, ASan and UBSan (the loader and
# everything it links instrumented the same way) in $BUILD_DIR (default build-fuzz), seeds it
# from scenarios/, tests/data/ and the regression inputs tests/data/fuzz/, and
# runs it. New interesting inputs go to $BUILD_DIR/fuzz-corpus (kept between runs); crashes,
# leaks, timeouts and out-of-memory inputs go to $CRASH_DIR (default $BUILD_DIR/fuzz-crashes).
# Every input found there should become a file in tests/data/fuzz/ (the
# FuzzRegression tests then check it gives a clean error).
#
# Environment: BUILD_DIR, CRASH_DIR, FUZZ_JOBS (parallel fuzzing processes, default 1),
#              JOBS (build parallelism, default 2).
# Exit status: 0 nothing found, 1 something found (listed), 2 build or usage error.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SECONDS_TO_RUN=${1:-120}
BUILD_DIR=$(realpath -m "${BUILD_DIR:-$ROOT/build-fuzz}")
CRASH_DIR=$(realpath -m "${CRASH_DIR:-$BUILD_DIR/fuzz-crashes}")
FUZZ_JOBS=${FUZZ_JOBS:-1}
JOBS=${JOBS:-2}
if ! [[ "$SECONDS_TO_RUN" =~ ^[0-9]+$ ]]; then
  echo "fuzz.sh: SECONDS must be a whole number, got '$SECONDS_TO_RUN'" >&2
  exit 2
fi
# clang and its runtime (libFuzzer, the sanitizers: libclang-rt-dev), installed when missing.
"$ROOT/scripts/install-deps.sh" clang libclang-rt-dev || exit 2
if ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz.sh: clang++ is needed (apt-get install clang libclang-rt-dev)" >&2
  exit 2
fi

generator=()
if [[ ! -f "$BUILD_DIR/CMakeCache.txt" ]] && command -v ninja >/dev/null 2>&1; then
  generator=(-G Ninja)
fi
CC=clang CXX=clang++ cmake -S "$ROOT" -B "$BUILD_DIR" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DAUVPLAN_FUZZ=ON -DAUVPLAN_BUILD_TESTS=OFF -DAUVPLAN_BUILD_EXAMPLES=OFF >/dev/null || exit 2
cmake --build "$BUILD_DIR" --target scenario_loader_fuzzer --parallel "$JOBS" || exit 2

corpus="$BUILD_DIR/fuzz-corpus"
mkdir -p "$corpus" "$CRASH_DIR"
seeds=("$ROOT/scenarios" "$ROOT/tests/data")
[[ -d "$ROOT/tests/data/fuzz" ]] && seeds+=("$ROOT/tests/data/fuzz")
parallel=()
if (( FUZZ_JOBS > 1 )); then
  parallel=(-jobs="$FUZZ_JOBS" -workers="$FUZZ_JOBS")
fi
stamp="$BUILD_DIR/fuzz.stamp"
touch "$stamp"

echo "fuzz.sh: fuzzing the scenario loader for ${SECONDS_TO_RUN} s (corpus $corpus, crashes $CRASH_DIR)"
# From scenarios/: the relative asset paths of the seeds and the dictionary (assets/*.stl,
# assets/site_map.bt) resolve, so mutated world.meshes and world.octomap entries reach the readers.
cd "$ROOT/scenarios"
set +e
ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1} \
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
  "$BUILD_DIR/tests/fuzz/scenario_loader_fuzzer" \
    -max_total_time="$SECONDS_TO_RUN" -timeout=10 -rss_limit_mb=4096 -max_len=65536 \
    -dict="$ROOT/tests/fuzz/scenario.dict" -artifact_prefix="$CRASH_DIR/" -print_final_stats=1 \
    "${parallel[@]}" "$corpus" "${seeds[@]}" > "$BUILD_DIR/fuzz.log" 2>&1
status=$?
set -e
grep -E "^#[0-9]+ +DONE|^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)|ERROR|SUMMARY|Test unit written" \
  "$BUILD_DIR/fuzz.log" || true

found=$(find "$CRASH_DIR" -type f -newer "$stamp" | sort)
if [[ -n "$found" ]] || (( status != 0 )); then
  echo "fuzz.sh: libFuzzer exit status $status; failing inputs (see $BUILD_DIR/fuzz.log):"
  echo "${found:-none saved}"
  exit 1
fi
echo "fuzz.sh: nothing found in ${SECONDS_TO_RUN} s; corpus: $(find "$corpus" -type f | wc -l) inputs"
