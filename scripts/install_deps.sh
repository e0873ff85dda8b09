#!/usr/bin/env bash
# Installs every Debian 12 package Furrow needs to build, test and run.
# Idempotent and non-interactive: safe to re-run. Needs root (or sudo).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev
  libsundials-dev
  libceres-dev
  libnlopt-cxx-dev
  liburdfdom-dev
  libyaml-cpp-dev
  liblcm-dev liblcm-bin liblcm-java
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libfmt-dev
  libjchart2d-java default-jre-headless
  python3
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
  exit 0
fi

echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
