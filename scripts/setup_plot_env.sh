#!/usr/bin/env bash
# Creates the Python virtual environment that `furrow plot` runs
# scripts/plot_study.py with, and installs scripts/requirements-plot.txt
# (pinned matplotlib and numpy) into it from PyPI.
#
#   FURROW_VENV    where the venv lives (default: <repo>/.venv-plot)
#   FURROW_PYTHON  the interpreter that creates it (default: python3)
#
# Idempotent, needs no root: a stamp file in the venv holds the hash of the
# requirements and the venv's Python version; when it matches and the venv
# imports matplotlib, nothing is installed and the script prints one line.
# A changed requirements file, a broken venv or a different Python
# rebuilds it. Debian needs python3-venv (scripts/install_deps.sh).
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="${FURROW_VENV:-$repo/.venv-plot}"
python="${FURROW_PYTHON:-python3}"
requirements="$repo/scripts/requirements-plot.txt"
stamp="$venv/.furrow-plot-stamp"

say() { echo "setup_plot_env: $*"; }
die() { echo "setup_plot_env: error: $*" >&2; exit 1; }

[ -f "$requirements" ] || die "$requirements: missing"
command -v "$python" >/dev/null 2>&1 ||
  die "'$python' not found: install python3 (scripts/install_deps.sh) or set FURROW_PYTHON"

# What the venv must match: the requirements and the creating Python.
want_version="$("$python" -c 'import sys; print(sys.version.split()[0])')"
want="$(sha256sum "$requirements" | cut -d' ' -f1) python-$want_version"

if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ] &&
   "$venv/bin/python" -c 'import matplotlib, numpy' >/dev/null 2>&1; then
  say "up to date ($venv)"
  exit 0
fi

# Rebuild from scratch: a venv of another Python or with leftovers of
# other pins is not worth repairing. Only ever remove a venv.
if [ -e "$venv" ]; then
  if [ -f "$venv/pyvenv.cfg" ]; then
    rm -rf "$venv"
  elif [ -n "$(ls -A "$venv" 2>/dev/null)" ]; then
    die "$venv exists and is not a virtual environment; remove it or set FURROW_VENV"
  fi
fi

say "creating $venv (Python $want_version)"
if ! "$python" -m venv "$venv" >/dev/null 2>&1; then
  rm -rf "$venv"
  die "'$python -m venv' failed: on Debian install python3-venv (scripts/install_deps.sh)"
fi

say "installing $(grep -cE '^[A-Za-z0-9]' "$requirements") pinned packages from $requirements"
if ! "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
       --no-input -r "$requirements"; then
  die "pip install -r $requirements failed (is PyPI reachable?); re-run this script when it is"
fi

# Check the install and build matplotlib's font cache now, not in the
# first plot.
"$venv/bin/python" -c 'import matplotlib; matplotlib.use("Agg"); import matplotlib.pyplot, numpy' ||
  die "the venv cannot import matplotlib after installing"

echo "$want" > "$stamp"
say "ready: $venv/bin/python (matplotlib $("$venv/bin/python" -c 'import matplotlib; print(matplotlib.__version__)'))"
