#!/usr/bin/env bash
# Installs what soilunit needs (Debian packages, only those missing), then
# configures and builds into build/. Idempotent: a second run only rebuilds.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(g++ cmake ninja-build libeigen3-dev libnlopt-cxx-dev libsqlite3-dev nlohmann-json3-dev
          libgtest-dev libbenchmark-dev libcli11-dev lammps liggghts openmpi-bin libopenmpi-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

build_type="${SOILUNIT_BUILD_TYPE:-Release}"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE="$build_type" ${SOILUNIT_CMAKE_ARGS:-}
cmake --build build -j "${SOILUNIT_JOBS:-$(nproc)}"
