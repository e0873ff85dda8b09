#!/usr/bin/env bash
# Runs one study on 1, 2 and 3 MPI processes (one run thread each, so the
# process count is the run parallelism), then on one process with a thread
# per core (what a single machine does without MPI), and prints the runs
# per second of each, the per-rank shares, the journal's and the
# dispatcher's cost per run, and whether the outputs equal the
# one-process run's.
#
# Usage: scripts/study_scaling.sh [STUDY.yaml] [PROCESS COUNTS...]
#   default: config/studies/mink_tag_spacing_quick.yaml 1 2 3
# Needs an MPI build (build/apps/furrow; FURROW=... for another binary).
set -euo pipefail
cd "$(dirname "$0")/.."
study="${1:-config/studies/mink_tag_spacing_quick.yaml}"
shift || true
counts=("$@")
[ "${#counts[@]}" -gt 0 ] || counts=(1 2 3)
furrow="${FURROW:-build/apps/furrow}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

mpi=(mpirun)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)  # Open MPI refuses root otherwise
cores="$(nproc)"
printf '%-9s %-8s %-9s %-8s %s\n' processes runs wall_s runs/s outputs
for n in "${counts[@]}" "threads"; do
  out="$work/n$n"
  cmd=("$furrow" study "$study" --out "$out" --jobs 1)
  if [ "$n" = threads ]; then
    cmd=("$furrow" study "$study" --out "$out" --jobs "$cores")
  elif [ "$n" -gt 1 ]; then
    flags=("${mpi[@]}")
    [ "$n" -gt "$cores" ] && flags+=(--oversubscribe)  # more processes than cores
    cmd=("${flags[@]}" -n "$n" "${cmd[@]}")
  fi
  t0=$(date +%s.%N)
  "${cmd[@]}" >"$work/n$n.out" 2>"$work/n$n.err"
  t1=$(date +%s.%N)
  runs=$(( $(wc -l <"$out/runs.csv") - 1 ))
  same="reference"
  if [ "$n" != "${counts[0]}" ]; then
    same="identical"
    for f in candidates.csv summary.json paths.csv searches.csv; do
      [ -e "$work/n${counts[0]}/$f" ] || continue
      cmp -s "$out/$f" "$work/n${counts[0]}/$f" || same="DIFFERENT ($f)"
    done
  fi
  label="$n"
  [ "$n" = threads ] && label="1x$cores"  # one process, a thread per core
  awk -v n="$label" -v r="$runs" -v a="$t0" -v b="$t1" -v s="$same" \
    'BEGIN { printf "%-9s %-8d %-9.1f %-8.1f %s\n", n, r, b - a, r / (b - a), s }'
  grep -E '^  (rank|journal|dispatch)' "$work/n$n.err" | sed 's/^/    /' || true
done
