#!/bin/sh
# Builds the libFuzzer targets with clang (build-fuzz/) and runs each for
# SECONDS (default 60) on its corpus in tests/fuzz_corpus/. New inputs that
# found new paths go into a scratch corpus; a crash stops with its input in
# build-fuzz/crash-*, to be fixed and then copied into tests/fuzz_corpus/.
set -eu
cd "$(dirname "$0")/.."
seconds=${1:-60}
CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSILT_FUZZ=ON -DSILT_NATIVE=OFF -DSILT_PYTHON=OFF \
  -DSILT_BUILD_TESTS=OFF -DSILT_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-fuzz -j2 --target fuzz_scene fuzz_obj fuzz_ply
# Each fuzzer runs on one core, so two run at once (the scene parser and the
# OBJ reader, then the PLY reader): each still gets SECONDS of a core.
fuzz() {
  target=$1
  scratch=build-fuzz/corpus-$target
  mkdir -p "$scratch"
  ASAN_OPTIONS=detect_leaks=1 build-fuzz/fuzz_$target -max_total_time="$seconds" -max_len=65536 \
    -artifact_prefix=build-fuzz/crash-$target- -print_final_stats=1 "$scratch" tests/fuzz_corpus/$target \
    > build-fuzz/fuzz-$target.log 2>&1 || true
}
report() {
  target=$1
  echo "fuzz: $target for $seconds s"
  grep -E "stat::number_of_executed_units|ERROR|SUMMARY|Done" build-fuzz/fuzz-$target.log || true
  if ls build-fuzz/crash-$target-* > /dev/null 2>&1; then echo "fuzz: $target crashed"; exit 1; fi
}
fuzz scene &
fuzz obj &
wait
report scene
report obj
fuzz ply
report ply
