#!/bin/sh
# Builds the test suite with AddressSanitizer and UndefinedBehaviorSanitizer
# in build-sanitize/ and runs its quick tests (the long validation runs are
# left to the Release suite: under the sanitizers they take ten times as
# long). Blender.ImportAndRender is left out too: the add-on is Python, and
# its silt run and surface (most of its 52 s here) are the command-line
# paths that the Render and Io tests sanitize. Any sanitizer report fails the
# test that triggered it.
set -eu
cd "$(dirname "$0")/.."
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSILT_SANITIZE=ON -DSILT_NATIVE=OFF -DSILT_PYTHON=OFF \
  -DSILT_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-sanitize -j2
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Two tests at once, one thread each (1.4 times faster than one at a time on
# two threads); the tests that compare thread counts set theirs.
export OMP_NUM_THREADS=1
ctest --test-dir build-sanitize -j2 --output-on-failure \
  -E 'Validation\.|Determinism\.|PlasticStress\.Identical|Checkpoint\.InterruptedAndResumed|Checkpoint\.Killed|ShippedScenes|Boundaries\.Mesh|Blender\.'
