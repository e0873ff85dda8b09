#!/usr/bin/env bash
# Builds Furrow and runs every test (ctest): unit and integration tests, the
# installed-package consumer check and the control-only build check.
# Installs the Debian packages first (a no-op when they are present) and adds
# the multicast route udpm:// needs where the host has none.
#
# With --sanitize, instead: the same tests on a clang-14 ASan + UBSan build
# and the threaded tests on a ThreadSanitizer build (scripts/sanitize.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
sanitize=0
case "${1:-}" in
  "") ;;
  --sanitize) sanitize=1 ;;
  *) echo "usage: scripts/test.sh [--sanitize]" >&2; exit 2 ;;
esac
bash scripts/install_deps.sh
# The process-to-process LCM tests use udpm:// on loopback.
bash scripts/multicast_route.sh
if [ "$sanitize" -eq 1 ]; then
  exec bash scripts/sanitize.sh all
fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
cd build
ctest --output-on-failure -j2
