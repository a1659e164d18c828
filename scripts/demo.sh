#!/usr/bin/env bash
# The main demo: builds rds (Release) and shows, for the Puma 560 at Corke's nominal pose qn, the forward
# kinematics, every inverse-kinematics configuration and the gravity torques; then plans a program with fly-by
# corners with the smooth and the ramp planner (cycle time, messages, CSV and SVG), and simulates it on the
# virtual controller (cascade + ODE), both planners side by side. Usage: scripts/demo.sh [POSE]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
pose=${1:-qn}
echo "== rds model check models/puma560.json"
build/release/bin/rds model check models/puma560.json
echo "== rds demo --model models/puma560.json --pose $pose"
build/release/bin/rds demo --model models/puma560.json --pose "$pose"
echo "== rds plan --model models/puma560.json --program models/programs/puma_corner.json (smooth, then ramp)"
echo "   (command trajectories and plots: build/demo/plan_{smooth,ramp}.{csv,svg})"
mkdir -p build/demo
for planner in smooth ramp; do
  echo "-- planner $planner"
  build/release/bin/rds plan --model models/puma560.json --program models/programs/puma_corner.json \
    --planner "$planner" --out "build/demo/plan_$planner.csv" --svg "build/demo/plan_$planner.svg" |
    sed -n '/"duration_s"/p;/"text"/p'
done
echo "== rds simulate --model models/puma560.json --program models/programs/puma_corner.json --planner both"
echo "   (the same program on the virtual controller: cascade control + ODE dynamics; [smooth, ramp];"
echo "    traces build/demo/sim_{smooth,ramp}.csv)"
build/release/bin/rds simulate --model models/puma560.json --program models/programs/puma_corner.json \
  --planner both --out build/demo/sim.csv
