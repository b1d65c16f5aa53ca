#!/bin/sh
# Builds the test suite with AddressSanitizer and UndefinedBehaviorSanitizer
# in build-sanitize/ and runs its quick tests (the long validation runs are
# left to the Release suite: under the sanitizers they take ten times as
# long). Blender.ImportAndRender is left out too: its time there is Blender's
# own, and its silt run and surface are the command-line paths that the
# Render and Io tests sanitize. Any sanitizer report fails the test that
# triggered it.
set -eu
cd "$(dirname "$0")/.."
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSILT_SANITIZE=ON -DSILT_NATIVE=OFF -DSILT_PYTHON=OFF \
  -DSILT_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-sanitize -j2
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-sanitize --output-on-failure \
  -E 'Validation\.|Determinism\.|PlasticStress\.Identical|Checkpoint\.InterruptedAndResumed|Checkpoint\.Killed|ShippedScenes|Boundaries\.Mesh|Blender\.'
