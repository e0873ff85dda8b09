#!/usr/bin/env bash
# Makes the project's Python venv and installs the Python package furrow
# into it (`pip install .`: scikit-build-core builds the C++ core and the
# pybind11 module with CMake, in build-python/, kept between installs).
#
#   FURROW_PY_VENV  where the venv lives (default: <repo>/.venv)
#   FURROW_PYTHON   the interpreter that creates it (default: python3)
#
# Idempotent and needs no root (the Debian packages come from
# scripts/install_deps.sh: python3-venv, python3-dev). The
# pinned requirements (scripts/requirements-python.txt) are installed when
# they change; the package is rebuilt when any file it is built from
# changes (a hash of python/, include/, src/, lcmtypes/, cmake/,
# CMakeLists.txt and pyproject.toml, kept in the venv). ccache is used
# when it is installed.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="${FURROW_PY_VENV:-$repo/.venv}"
python="${FURROW_PYTHON:-python3}"
requirements="$repo/scripts/requirements-python.txt"

say() { echo "setup_python: $*"; }
die() { echo "setup_python: error: $*" >&2; exit 1; }

command -v "$python" >/dev/null 2>&1 ||
  die "'$python' not found: install python3 (scripts/install_deps.sh) or set FURROW_PYTHON"
want_version="$("$python" -c 'import sys; print(sys.version.split()[0])')"

if [ -e "$venv" ] && { [ ! -f "$venv/pyvenv.cfg" ] ||
     [ "$("$venv/bin/python" -c 'import sys; print(sys.version.split()[0])' 2>/dev/null)" != "$want_version" ]; }; then
  [ -f "$venv/pyvenv.cfg" ] || die "$venv exists and is not a virtual environment; remove it or set FURROW_PY_VENV"
  say "rebuilding $venv (not Python $want_version)"
  rm -rf "$venv"
fi
if [ ! -e "$venv" ]; then
  say "creating $venv (Python $want_version)"
  "$python" -m venv "$venv" >/dev/null 2>&1 ||
    { rm -rf "$venv"; die "'$python -m venv' failed: on Debian install python3-venv (scripts/install_deps.sh)"; }
fi

req_stamp="$venv/.furrow-requirements"
req_hash="$(cat "$requirements" "$repo/scripts/requirements-plot.txt" | sha256sum | cut -d' ' -f1)"
if [ ! -f "$req_stamp" ] || [ "$(cat "$req_stamp")" != "$req_hash" ]; then
  say "installing the pinned requirements ($requirements)"
  (cd "$repo/scripts" && "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
     --no-input -r "$requirements") ||
    die "pip install -r $requirements failed (is PyPI reachable?); re-run this script when it is"
  echo "$req_hash" > "$req_stamp"
fi

pkg_stamp="$venv/.furrow-package"
pkg_hash="$(cd "$repo" && find python include src lcmtypes cmake CMakeLists.txt pyproject.toml \
              -type f ! -name '*.pyc' -print0 | sort -z | xargs -0 sha256sum | sha256sum | cut -d' ' -f1)"
if [ -f "$pkg_stamp" ] && [ "$(cat "$pkg_stamp")" = "$pkg_hash" ] &&
   "$venv/bin/python" -c 'import furrow, furrow_lcm' >/dev/null 2>&1; then
  say "up to date ($venv)"
  exit 0
fi
cmake_args="${CMAKE_ARGS:-}"
if command -v ccache >/dev/null 2>&1; then
  cmake_args="$cmake_args -DCMAKE_CXX_COMPILER_LAUNCHER=ccache"
fi
say "building and installing the furrow package into $venv (C++ build in build-python/)"
(cd "$repo" && CMAKE_ARGS="$cmake_args" CMAKE_BUILD_PARALLEL_LEVEL="${CMAKE_BUILD_PARALLEL_LEVEL:-2}" \
   "$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-input \
   --no-build-isolation .) || die "pip install . failed (see the compiler's messages above)"
"$venv/bin/python" -c 'import furrow, furrow_lcm' || die "the venv cannot import furrow after installing"
echo "$pkg_hash" > "$pkg_stamp"
say "ready: $venv/bin/python (import furrow)"
