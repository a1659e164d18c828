#!/usr/bin/env bash
# Installs exactly what RDS needs to build, test and benchmark, from Debian 12 (bookworm) packages.
# Idempotent; runs as root on a bare machine (uses sudo when not root). Usage: scripts/install-deps.sh
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config ccache git ca-certificates
  # libraries the build finds the CMake way
  libeigen3-dev        # Eigen3: kinematics and the reference dynamics
  libode-dev           # ODE 0.16 (pkg-config ode): the multibody backend
  cyclonedds-dev cyclonedds-tools  # Cyclone DDS C API + idlc (server, client)
  nlohmann-json3-dev   # model, program and job files
  libsqlite3-dev       # job store
  libcli11-dev         # the rds command line
  libspdlog-dev        # logging
  libgtest-dev libgmock-dev  # tests
  libbenchmark-dev     # bench/
  libmujoco-dev        # peer in bench/ (MuJoCo 2.2)
  libgl-dev libopengl-dev libglx-dev libqhull-dev  # what MuJoCo's CMake config asks for (OpenGL, qhull headers)
  libjs-d3             # the plots of the ISO 9283 report.html (inlined into the page)
  chromium fonts-dejavu-core  # tests: the report rendered headless, its screenshot checked
  zlib1g-dev           # tests: reading that screenshot (PNG)
  clang-14 libclang-rt-14-dev  # scripts/fuzz.sh: libFuzzer with ASan + UBSan (tests/fuzz)
  openssl              # scripts/make-pki.sh: the DDS Security PKI (the tests make one)
  libfastrtps-dev fastddsgen  # rds-fastdds: the client on eProsima Fast DDS 2.9 (types by fastddsgen, Java)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
