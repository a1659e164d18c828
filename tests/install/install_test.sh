#!/usr/bin/env bash
# The installed package as a user meets it: `cmake --install` of this build into a fresh prefix, the example
# client_cpp/examples/olp_loop.cpp configured with find_package(rds) and built against it, then run against the
# installed rds-server on a private DDS domain (loopback only); the server is stopped by its pid.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR [FLAGS]   (FLAGS: the build's sanitizer flags, for compiling and
# linking the example the same way: Eigen's allocation differs under AddressSanitizer)
set -euo pipefail
build=$1 source=$2 flags=${3:-}
prefix=$(mktemp -d /tmp/rds-install-test.XXXXXX)
server=""
cleanup() {
  [ -n "$server" ] && kill "$server" 2>/dev/null && wait "$server" 2>/dev/null
  rm -rf "$prefix"
}
trap cleanup EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
test -x "$prefix/bin/rds-server" && test -x "$prefix/bin/rds" && test -f "$prefix/lib/cmake/rds/rdsConfig.cmake"
cmake -S "$source/client_cpp/examples" -B "$prefix/examples" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" >/dev/null
cmake --build "$prefix/examples" >/dev/null
# Domain 231: outside the range the C++ fixtures claim ([100, 230)), used by this test only.
export CYCLONEDDS_URI='<General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>60</MaxAutoParticipantIndex></Discovery>'
"$prefix/bin/rds-server" --domain 231 --server-id installed --models "$prefix/share/rds/models" --log-level warn &
server=$!
out=$("$prefix/examples/olp_loop" installed 231)
echo "$out"
grep -q "^cycle time [0-9.]* s, largest following error .* rad, .* on installed$" <<<"$out"
kill -TERM "$server"
wait "$server"
server=""
echo "install test: the installed package builds and runs the OLP loop"
