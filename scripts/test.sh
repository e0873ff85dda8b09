#!/usr/bin/env bash
# Builds Furrow and runs every test (ctest): unit and integration tests, the
# installed-package consumer check and the control-only build check.
# Installs the Debian packages first (a no-op when they are present) and adds
# the multicast route udpm:// needs where the host has none.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
# The process-to-process LCM tests use udpm:// on loopback.
bash scripts/multicast_route.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
cd build
ctest --output-on-failure -j2
