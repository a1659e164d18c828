#!/usr/bin/env bash
# The main demo: builds rds (Release) and runs the Puma 560 program models/programs/puma_corner.json (a LIN corner
# and a CIRC with fly-by) on the virtual controller (RCS interpolator, cascade control, ODE dynamics) with the
# smooth and the ramp planner, both summaries side by side, traces and plots in build/demo/; then plans it with
# both planners (cycle time, messages, CSV and SVG), and shows the kinematics and gravity torques underneath at
# Corke's nominal pose qn. Usage: scripts/demo.sh [POSE]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
pose=${1:-qn}
mkdir -p build/demo
echo "== rds simulate --model models/puma560.json --program models/programs/puma_corner.json --planner both"
echo "   (the program on the virtual controller: cascade control + ODE dynamics; [smooth, ramp];"
echo "    traces and plots build/demo/sim_{smooth,ramp}.{csv,svg}, the two compared: build/demo/sim.svg)"
build/release/bin/rds simulate --model models/puma560.json --program models/programs/puma_corner.json \
  --planner both --out build/demo/sim.csv --svg build/demo/sim.svg
echo "== rds plan --model models/puma560.json --program models/programs/puma_corner.json (smooth, then ramp)"
echo "   (command trajectories and plots: build/demo/plan_{smooth,ramp}.{csv,svg})"
for planner in smooth ramp; do
  echo "-- planner $planner"
  build/release/bin/rds plan --model models/puma560.json --program models/programs/puma_corner.json \
    --planner "$planner" --out "build/demo/plan_$planner.csv" --svg "build/demo/plan_$planner.svg" |
    sed -n '/"duration_s"/p;/"text"/p'
done
echo "== rds model check models/puma560.json"
build/release/bin/rds model check models/puma560.json
echo "== rds demo --model models/puma560.json --pose $pose"
build/release/bin/rds demo --model models/puma560.json --pose "$pose"
