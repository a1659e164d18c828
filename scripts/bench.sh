#!/usr/bin/env bash
# Builds the Google Benchmark suite (bench/) in Release in build/bench and runs rds beside MuJoCo on the same arm,
# in the same binary run; ends with the comparison tables that docs/PERFORMANCE.md records.
# Usage: scripts/bench.sh [Google Benchmark flags, e.g. --benchmark_filter=rnea]
# Env:   RDS_MODEL=<model.json> (default models/puma560.json), BENCH_REPETITIONS (default 5), JOBS (build jobs).
# Raw results: build/bench/bench_<layer>.json and .txt. Run it on an otherwise idle machine.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build/bench"
reps="${BENCH_REPETITIONS:-5}"

generator=()
if [ ! -f "$build/CMakeCache.txt" ] && command -v ninja >/dev/null; then generator=(-G Ninja); fi
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DRDS_BUILD_BENCH=ON \
  -DRDS_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" --target bench_kinematics bench_dynamics bench_ode bench_control bench_rcs bench_session bench_jobs bench_queue ode_accuracy -j "${JOBS:-$(nproc)}"

cpu="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
echo "bench.sh: $(date -u +%F) | $cpu, $(nproc) cores | $(uname -sr) | $(. /etc/os-release && echo "$PRETTY_NAME")"
echo "bench.sh: load average $(cut -d' ' -f1-3 /proc/loadavg) (figures are only meaningful on an idle machine)"

for layer in kinematics dynamics ode control rcs session; do
  echo
  echo "=== bench_$layer"
  "$build/bench/bench_$layer" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
    --benchmark_out="$build/bench_$layer.json" --benchmark_out_format=json "$@" 2>&1 \
    | tee "$build/bench_$layer.txt"
done

echo
echo "=== bench_jobs (the ISO 9283 grid: one repetition, it takes a minute)"
"$build/bench/bench_jobs" --benchmark_out="$build/bench_jobs.json" --benchmark_out_format=json "$@" 2>&1 \
  | tee "$build/bench_jobs.txt"

echo
echo "=== bench_queue (the grid through rds-server's job queue beside rds iso9283 --jobs 2; the store's rate)"
"$build/bench/bench_queue" --benchmark_out="$build/bench_queue.json" --benchmark_out_format=json "$@" 2>&1 \
  | tee "$build/bench_queue.txt"

echo
echo "=== summary (mean of $reps repetitions; p99 / max of single calls, worst repetition; µs)"
for layer in kinematics dynamics ode control rcs session; do
  grep '^|' "$build/bench_$layer.txt" | { [ "$layer" = kinematics ] && cat || tail -n +3; }
done
echo "bench.sh: load average after the run $(cut -d' ' -f1-3 /proc/loadavg)"
