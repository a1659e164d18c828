#!/usr/bin/env bash
# Builds the whole project with AddressSanitizer + UndefinedBehaviorSanitizer (Eigen's own asserts on) in
# build/asan and runs every test with CTest. The last line is CTest's summary.
# With --tsan: ThreadSanitizer instead, in build/tsan, for the tests of the threaded parts (rds-server, the
# client library, the job queue; docs/reliability.md).
# Usage: scripts/test.sh [--tsan]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
if [ "${1:-}" = "--tsan" ]; then
  cmake -S . -B build/tsan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
    -DRDS_TSAN=ON -DRDS_BUILD_TESTS=ON >/dev/null
  cmake --build build/tsan -j "$jobs" --target rds-server rds rds_server_tests rds_server_parts_tests \
    rds_server_jobs_tests rds_jobs_tests rds_test_client rds_server_security_tests rds_secure_probe
  export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tests/tsan.supp"
  ctest --test-dir build/tsan -j "$jobs" --output-on-failure \
    -R "^(ServerTest|FullServerTest|QuickReclaimTest|ServicesTest|LoadTest|HeavyLoadTest|ServerConfig|WorkerPool|JobServerTest|JobRunner|JobStore|SecureServerTest|SecureJobServerTest)\."
  exit
fi
cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
  -DRDS_SANITIZE=ON -DRDS_BUILD_TESTS=ON >/dev/null
cmake --build build/asan -j "$jobs"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build/asan -j "$jobs" --output-on-failure
