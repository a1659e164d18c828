#!/usr/bin/env bash
# The main demo: builds rds (Release) and runs the Puma 560 program models/programs/puma_corner.json (a LIN corner
# and a CIRC with fly-by) on the virtual controller (RCS interpolator, cascade control, ODE dynamics) with the
# smooth and the ramp planner, both summaries side by side, traces and plots in build/demo/; then plans it with
# both planners (cycle time, messages, CSV and SVG), and shows the kinematics and gravity torques underneath at
# Corke's nominal pose qn. In between it starts rds-server on a private DDS domain (loopback only), runs the same
# program through it from this shell (the output is the local run's, byte for byte) and stops it.
# Usage: scripts/demo.sh [POSE]   (RDS_DEMO_DOMAIN: the domain id, default 211)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
pose=${1:-qn}
mkdir -p build/demo
echo "== rds simulate --model models/puma560.json --program models/programs/puma_corner.json --planner both"
echo "   (the program on the virtual controller: cascade control + ODE dynamics; [smooth, ramp];"
echo "    traces and plots build/demo/sim_{smooth,ramp}.{csv,svg}, the two compared: build/demo/sim.svg)"
build/release/bin/rds simulate --model models/puma560.json --program models/programs/puma_corner.json \
  --planner both --out build/demo/sim.csv --svg build/demo/sim.svg | tee build/demo/local.json
# The same program on rds-server: a server process on a private DDS domain (loopback only), the client in this
# shell; the output must be the local run's, byte for byte.
domain=${RDS_DEMO_DOMAIN:-211}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-'<General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex></Discovery>'}
echo "== rds-server --domain $domain --server-id demo &   (virtual controllers over Cyclone DDS, loopback only)"
build/release/bin/rds-server --domain "$domain" --server-id demo --log-level warn &
server=$!
trap 'kill "$server" 2>/dev/null || true' EXIT
echo "== rds servers --domain $domain"
build/release/bin/rds servers --domain "$domain" --wait 1
echo "== rds simulate ... --planner both --server demo --domain $domain   (the same run, on the server)"
build/release/bin/rds simulate --model models/puma560.json --program models/programs/puma_corner.json \
  --planner both --out build/demo/remote.csv --svg build/demo/sim.svg --server demo --domain "$domain" \
  >build/demo/remote.json  # (the same plots: drawn again over the local run's)
for f in remote.json:local.json remote_smooth.csv:sim_smooth.csv remote_ramp.csv:sim_ramp.csv; do
  cmp "build/demo/${f%%:*}" "build/demo/${f##*:}"
done
echo "   summary and traces identical to the local run (build/demo/remote.json, remote_{smooth,ramp}.csv)"
kill -TERM "$server" && wait "$server"
trap - EXIT
echo "== rds-server stopped (SIGTERM: exit 0)"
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
