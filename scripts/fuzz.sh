#!/usr/bin/env bash
# Fuzzes what RDS reads from outside with libFuzzer under ASan + UBSan (docs/reliability.md "Fuzzing"):
#   model    machine data: load, validate, both dynamics worlds, the cascade design, a first IPO cycle
#   program  robot programs: parse for the Puma 560 and the KR 16, plan whole
#   spec     ISO 9283 test specs as JOB_SUBMIT checks them: parse, cube, test paths
#   wire     request samples in CDR, through Cyclone's deserialiser to a real server in this process
# Usage: scripts/fuzz.sh [SECONDS] [HARNESS...]    (default: 60 s for each of the four)
#   RDS_FUZZ_RUNS=N      stop a harness after N executions if that comes before SECONDS
#   RDS_FUZZ_PARALLEL=K  harnesses at once (default: one per core)
#
# Builds build/fuzz with clang-14, then runs the harnesses (as many at once as there are cores) for SECONDS
# each on its corpus, build/fuzz/corpus/<harness>, seeded from the shipped files and kept from run to run (a
# later run goes on from what earlier ones found), with the dictionary tests/fuzz/dict/<harness>.dict.
# A crash, a sanitizer report, an input over 1 s (the spec and wire harnesses: see kTimeout), a leak or
# 2 GiB of memory is a finding: its input is kept as build/fuzz/findings/<harness>/<kind>-<sha1>, the script
# says so and exits 1. Once fixed, copy the input to tests/fuzz/regressions/<harness>/: CTest replays it.
# The last lines: one per harness, with its executions, executions per second, coverage and corpus size
# (each also in build/fuzz/<harness>.tsv, with the date).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(model program spec wire)
case "$seconds" in '' | *[!0-9]*) echo "usage: scripts/fuzz.sh [SECONDS] [model|program|spec|wire ...]" >&2; exit 2 ;; esac
for h in "${harnesses[@]}"; do
  case "$h" in model | program | spec | wire) ;; *) echo "fuzz.sh: no harness \"$h\" (model, program, spec, wire)" >&2; exit 2 ;; esac
done
command -v clang++-14 >/dev/null || { echo "fuzz.sh: clang++-14 missing (scripts/install-deps.sh)" >&2; exit 1; }

out=build/fuzz
CC=clang-14 CXX=clang++-14 cmake -S . -B "$out" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O2 -g" \
  -DCMAKE_C_FLAGS_DEBUG="-O2 -g" -DRDS_FUZZ=ON -DRDS_BUILD_TESTS=OFF -DRDS_FASTDDS=OFF >/dev/null
cmake --build "$out" -j "$(nproc)" --target $(printf 'fuzz_%s ' "${harnesses[@]}")

# Seeds: the shipped files and tests/fuzz/corpus (the wire's are written by its harness: CDR of these types).
declare -A seeds=([model]="models" [program]="models/programs tests/fuzz/corpus/program"
                  [spec]="tests/fuzz/corpus/spec")
# Seconds an input may take in this instrumented build before it is a hang. The build runs Eigen's small
# dynamic matrices 20-125 times slower than Release (docs/reliability.md "Time limits"): the limits are about
# 1 s of Release time for a spec's cube search and a program's plan (a long slow LIN that plans in 0.22 s in
# Release took 12 s here: 5 s stopped the program harness), far less for a model.
declare -A timeout=([model]=2 [program]=30 [spec]=30 [wire]=100)
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export RDS_FUZZ_DOMAIN=${RDS_FUZZ_DOMAIN:-230}  # the wire harness's server (tests use 100..229)

run_one() {
  local h=$1 corpus=$out/corpus/$1 findings=$out/findings/$1
  mkdir -p "$corpus" "$findings"
  if [ "$h" = wire ]; then
    RDS_FUZZ_WRITE_SEEDS="$corpus" "$out/fuzz/fuzz_wire" >/dev/null 2>&1
  else
    for d in ${seeds[$h]}; do find "$d" -maxdepth 1 -name '*.json' -exec cp -n {} "$corpus/" \;; done
  fi
  "$out/fuzz/fuzz_$h" "$corpus" -dict="tests/fuzz/dict/$h.dict" -max_total_time="$seconds" \
    -timeout="${timeout[$h]}" -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="$findings/" \
    -print_final_stats=1 -close_fd_mask=1 ${RDS_FUZZ_RUNS:+-runs=$RDS_FUZZ_RUNS} >"$out/$h.log" 2>&1
}

# One line of figures from a harness's log: executions, per second, coverage, corpus size, peak RSS.
stats() {
  local h=$1 log=$out/$1.log
  st() { sed -n "s/^stat::$1: *//p" "$log" | tail -1; }
  local cov
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$h" "$(st number_of_executed_units)" "$(st average_exec_per_sec)" \
    "${cov:-?}" "$(find "$out/corpus/$h" -type f | wc -l)" "$(st peak_rss_mb)" "$(date -u +%FT%TZ)"
}

parallel=${RDS_FUZZ_PARALLEL:-$(nproc)}
status=0
pids=()
for h in "${harnesses[@]}"; do
  echo "fuzz.sh: $h for $seconds s${RDS_FUZZ_RUNS:+ or $RDS_FUZZ_RUNS executions} (log: $out/$h.log)"
  run_one "$h" &
  pids+=("$!:$h")
  while [ "$(jobs -rp | wc -l)" -ge "$parallel" ]; do sleep 1; done
done
for p in "${pids[@]}"; do
  wait "${p%%:*}" || { echo "fuzz.sh: ${p#*:}: FINDING (see $out/${p#*:}.log and $out/findings/${p#*:}/)" >&2; status=1; }
done
{
  printf 'harness\texecutions\texec_per_s\tcoverage\tcorpus\tpeak_rss_mb\tended\n'
  for h in "${harnesses[@]}"; do stats "$h" | tee "$out/$h.tsv"; done
} | awk -F'\t' '{ printf "%-8s %11s %10s %9s %7s %12s  %s\n", $1, $2, $3, $4, $5, $6, $7 }'
exit $status
