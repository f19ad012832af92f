#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, AddressSanitizer and UBSan in their own
# build directory and runs each for a bounded time; fails if any target finds a crash, a
# hang (-timeout), a leak or a sanitizer report. See fuzz/README.md.
#
#   scripts/fuzz.sh                          # every target, 30 s each
#   SMD_FUZZ_SECONDS=300 scripts/fuzz.sh obj bvh   # some targets, longer
#
# Environment: SMD_FUZZ_BUILD_DIR (build-fuzz), SMD_FUZZ_SECONDS (30), SMD_FUZZ_SEED (1; 0:
# random), SMD_FUZZ_PARALLEL
# (targets at a time; nproc), SMD_JOBS (compile jobs; nproc), SMD_SHARED_DATA.
# Each target starts from fuzz/corpus/<target>/ (committed seeds), the seeds make_seeds
# writes, the inputs earlier runs kept in $SMD_FUZZ_BUILD_DIR/corpus/<target>/ and, where
# present, files from ../shared/data; findings are written to
# $SMD_FUZZ_BUILD_DIR/findings/<target>-crash-<sha1> (reproduce: run the fuzzer on that file).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
fuzz_dir="${SMD_FUZZ_BUILD_DIR:-build-fuzz}"
seconds="${SMD_FUZZ_SECONDS:-30}"
shared="${SMD_SHARED_DATA:-$root/../shared/data}"

if ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz: clang++ is missing (scripts/install-deps.sh installs clang)" >&2
  exit 1
fi
cmake -S . -B "$fuzz_dir" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DSMD_FUZZ=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$fuzz_dir" -j "${SMD_JOBS:-$(nproc)}"

bin="$fuzz_dir/fuzz"
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$bin"/*_fuzzer; do targets+=("$(basename "$f" _fuzzer)"); done
fi
seeds="$fuzz_dir/seeds"
rm -rf "$seeds"
"$bin/make_seeds" "$seeds"
"$bin/make_model_seeds" "$seeds"
mkdir -p "$fuzz_dir/findings" "$fuzz_dir/logs"

# Inputs from the shared data beside the checkout, when it is there: the hierarchies of two
# CMU clips of each skeleton with their first 5 frames (whole clips are 100-400 KB, which
# slows every execution), written into the build directory, never into the repo.
if [ -d "$shared/cmu-mocap" ]; then
  mkdir -p "$seeds/bvh"
  for d in "$shared/cmu-mocap"/bvh*; do
    # The list is read whole, not cut with `head`: under pipefail, head closing the pipe
    # while sort still writes kills sort with SIGPIPE and the script with exit 141.
    mapfile -t clips < <(find "$d" -name '*.bvh' | sort)
    for f in "${clips[@]:0:2}"; do
      awk '/^Frames:/ { print "Frames: 5"; next }
           m { print; if (++n == 5) exit; next }
           { print }
           /^Frame Time:/ { m = 1 }' "$f" > "$seeds/bvh/$(basename "$d")-$(basename "$f")"
    done
  done
fi

# Every sanitizer report aborts, so it is a finding the run keeps. The leak check stays on,
# with no suppressions.
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

# One target: fuzz for $seconds from every corpus directory it has; writes its log and a
# one-line result.
run_target() {
  local t="$1" exe="$bin/${1}_fuzzer" work="$fuzz_dir/corpus/$1" log="$fuzz_dir/logs/$1.log"
  local dirs=("$work") rc=0
  mkdir -p "$work"
  [ -d "fuzz/corpus/$t" ] && dirs+=("fuzz/corpus/$t")
  [ -d "$seeds/$t" ] && dirs+=("$seeds/$t")
  # A fixed seed (SMD_FUZZ_SEED, default 1): from the same corpus CI walks the same inputs,
  # so a finding reproduces and CI does not pass or fail by luck; SMD_FUZZ_SEED=0 draws one.
  "$exe" -seed="${SMD_FUZZ_SEED:-1}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$fuzz_dir/findings/$t-" "${dirs[@]}" >"$log" 2>&1 || rc=$?
  local runs
  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  printf '%-18s %10s executions  %s\n' "$t" "${runs:-?}" \
    "$([ $rc -eq 0 ] && echo ok || echo "FAILED (exit $rc)")" >"$fuzz_dir/logs/$t.result"
  return $rc
}

# Targets run side by side, SMD_FUZZ_PARALLEL at a time (default: one per core).
parallel="${SMD_FUZZ_PARALLEL:-$(nproc)}"
for t in "${targets[@]}"; do
  rm -f "$fuzz_dir/logs/$t.result"
  if [ ! -x "$bin/${t}_fuzzer" ]; then
    echo "fuzz: no target '$t' in $bin" >&2
    printf '%-18s %10s executions  %s\n' "$t" - "FAILED (not built)" >"$fuzz_dir/logs/$t.result"
    continue
  fi
  while [ "$(jobs -rp | wc -l)" -ge "$parallel" ]; do wait -n || true; done
  echo "fuzz: $t for ${seconds} s"
  run_target "$t" &
done
wait || true

failed=()
echo "fuzz: summary (${seconds} s per target, $parallel at a time)"
for t in "${targets[@]}"; do
  result="$(cat "$fuzz_dir/logs/$t.result" 2>/dev/null || echo "$t ? FAILED (no result)")"
  echo "  $result"
  case "$result" in *FAILED*)
    failed+=("$t")
    grep -E "ERROR|SUMMARY|fuzz check failed|runtime error|Test unit written" \
      "$fuzz_dir/logs/$t.log" 2>/dev/null | head -8 | sed 's/^/    /' || true ;;
  esac
done
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: findings in: ${failed[*]} (inputs under $fuzz_dir/findings/, logs under $fuzz_dir/logs/)"
  exit 1
fi
