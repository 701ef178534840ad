#!/usr/bin/env bash
# The libFuzzer targets (tests/fuzz/fuzz_*.c), one per loader: build them with clang in
# build/fuzz (ASan + UBSan + libFuzzer coverage), make each one's seed corpus from the shipped
# files, replay the regression inputs (tests/fuzz/regress/<target>/: every crash found, once
# fixed), then fuzz each target for SECONDS (default 20). A crash stops with the input saved in
# build/fuzz/artifacts/ and exit 1.
#   scripts/fuzz.sh [SECONDS] [TARGET...]    TARGET: scenario vehicle catalogue fleet world asc
#                                            xyz current bt checkpoint command (default: all)
# Without clang it says so and exits 0 (scripts/deps.sh installs it).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
secs=${1:-20}
[ $# -gt 0 ] && shift
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(scenario vehicle catalogue fleet world asc xyz current bt
                                     checkpoint command)
if ! command -v clang >/dev/null || ! command -v clang++ >/dev/null; then
  echo "== shoal fuzz: clang is not installed: skipped (scripts/deps.sh installs it)"
  exit 0
fi
dir="$here/build/fuzz"
mkdir -p "$here/build"
echo "== shoal fuzz: building the targets (clang, ASan + UBSan + libFuzzer) in $dir"
CC=clang CXX=clang++ "$here/scripts/build.sh" "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSHOAL_FUZZ=ON -DSHOAL_BUILD_TESTS=OFF -DSHOAL_BUILD_BENCH=OFF
work=$(mktemp -d /tmp/shoal-fuzz-run-XXXXXX)
trap 'rm -rf "$work"' EXIT
mkdir -p "$dir/artifacts"
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# Seeds: the shipped files of each kind.
seed() { # seed TARGET FILES...
  local t=$1; shift
  mkdir -p "$work/seed/$t"
  cp "$@" "$work/seed/$t/"
}
seed scenario "$here"/scenarios/*.yaml
seed vehicle "$here"/vehicle/*.yaml
seed catalogue "$here"/modules/catalogue/*.yaml
seed fleet "$here"/fleet/*.yaml
seed world "$here"/world/data/*.yaml "$here"/tests/data/world/*_world.yaml
seed asc "$here"/tests/data/world/*.asc
seed xyz "$here"/tests/data/world/*.xyz
seed current "$here"/tests/data/world/current.txt
seed command "$here"/tests/fuzz/corpus/command/*
mkdir -p "$work/seed/bt" "$work/seed/checkpoint" "$work/ck"
"$dir/shoal" world build "$here/tests/data/world/arch_world.yaml" -o "$work/seed/bt/arch.bt" \
  >/dev/null 2>&1
# A checkpoint of tests/fuzz/checkpoint_seed.yaml, run from the repository root (the checkpoint
# names the scenario by that relative path); the target resumes from mutants of it beside that
# run's logs.
(cd "$here" && "$dir/shoal" run tests/fuzz/checkpoint_seed.yaml -o "$work/ck/run" \
  --checkpoint-every 2 --no-plots >/dev/null 2>&1)
cp "$work/ck/run/checkpoint.bin" "$work/seed/checkpoint/"
export SHOAL_FUZZ_CHECKPOINT_RUN="$work/ck/run"

# One target per core at a time (each libFuzzer process is single-threaded); the table is printed
# in the targets' order once all have run.
fuzz_one() { # fuzz_one TARGET: writes $work/TARGET.result (executions, exec/s, crashes)
  local t=$1 exe="$dir/tests/fuzz/fuzz_$1" log="$work/$1.log"
  if [ -d "$here/tests/fuzz/regress/$t" ]; then
    if ! "$exe" -close_fd_mask=2 "$here/tests/fuzz/regress/$t"/* >"$log.regress" 2>&1; then
      echo "regress" >"$work/$t.result"
      return
    fi
  fi
  mkdir -p "$work/corpus/$t"
  local crashes=0
  if ! "$exe" -max_total_time="$secs" -timeout=20 -rss_limit_mb=2560 -close_fd_mask=2 \
       -print_final_stats=1 -artifact_prefix="$dir/artifacts/$t-" \
       "$work/corpus/$t" "$work/seed/$t" >"$log" 2>&1; then
    crashes=1
  fi
  local runs rate
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
  echo "${runs:-?} ${rate:-?} $crashes" >"$work/$t.result"
}
par=$(nproc 2>/dev/null || echo 2)
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$par" ]; do wait -n || true; done
  fuzz_one "$t" &
done
wait

status=0
printf '%-11s %12s %9s %7s\n' target executions exec/s crashes
for t in "${targets[@]}"; do
  read -r runs rate crashes <"$work/$t.result" || { runs=?; rate=?; crashes=1; }
  if [ "$runs" = regress ]; then
    echo "fuzz_$t: a regression input fails again:"; tail -n 40 "$work/$t.log.regress"
    status=1
    continue
  fi
  printf '%-11s %12s %9s %7s\n' "$t" "$runs" "$rate" "$crashes"
  if [ "$crashes" != 0 ]; then tail -n 60 "$work/$t.log"; status=1; fi
done
exit $status
