#!/usr/bin/env bash
# Installs every Debian 12 package Furrow needs to build, test and run,
# then the Python venv for plotting studies (scripts/setup_plot_env.sh) and
# the project venv with the Python package furrow (scripts/setup_python.sh).
# Idempotent and non-interactive: safe to re-run. Needs root (or sudo).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev
  libsundials-dev
  libceres-dev
  libnlopt-cxx-dev
  liburdfdom-dev
  libfcl-dev  # collision checking of the body and arm links (plant)
  libyaml-cpp-dev
  nlohmann-json3-dev  # summary.json is written with nlohmann-json
  libproj-dev  # GeoJSON fields: WGS84 or a named CRS to the local ENU frame
  liblcm-dev liblcm-bin liblcm-java
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libfmt-dev
  libjchart2d-java default-jre-headless
  default-jdk-headless  # javac, jar: the Java LCM types jar for lcm-spy
  python3 python3-venv
  python3-dev  # the Python package furrow (python/, scripts/setup_python.sh)
  iproute2  # ip: the multicast route udpm:// needs on hosts without one
  openmpi-bin libopenmpi-dev  # mpirun and MPI for studies across processes and hosts
  chromium  # headless: the ctest report_render_chromium opens every furrow report in it
  # The sanitizer and fuzz stages (scripts/sanitize.sh, scripts/fuzz.sh):
  # clang-14 with its sanitizer runtimes, libFuzzer, and the OpenMP that
  # SUNDIALS' CMake package requires of the compiler.
  clang-14 libclang-rt-14-dev libfuzzer-14-dev libomp-14-dev
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  SUDO="sudo"
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages already installed"
else
  echo "install_deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# The two Python venvs, each a no-op when it is up to date. Under sudo
# they are made as the invoking user, so the venvs in the work tree are
# not root's.
as_user() {
  if [ "$(id -u)" -eq 0 ] && [ -n "${SUDO_USER:-}" ] && [ "$SUDO_USER" != root ]; then
    sudo -u "$SUDO_USER" env ${FURROW_VENV:+FURROW_VENV="$FURROW_VENV"} \
      ${FURROW_PY_VENV:+FURROW_PY_VENV="$FURROW_PY_VENV"} \
      ${FURROW_PYTHON:+FURROW_PYTHON="$FURROW_PYTHON"} bash "$@"
  else
    bash "$@"
  fi
}
here="$(dirname "${BASH_SOURCE[0]}")"
# `furrow plot` and `furrow report`: pinned matplotlib from PyPI.
as_user "$here/setup_plot_env.sh"
# The Python package furrow in the project's venv (.venv): builds the C++
# core with the bindings in build-python/.
as_user "$here/setup_python.sh"
