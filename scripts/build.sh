#!/usr/bin/env bash
# Release build of the rds command line, rds-server, rds-fastdds and the libraries in build/release. Usage: scripts/build.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DRDS_BUILD_TESTS=OFF >/dev/null
cmake --build build/release -j "$(nproc 2>/dev/null || echo 2)"
echo "built: build/release/bin/rds, build/release/bin/rds-server, build/release/bin/rds-fastdds"
