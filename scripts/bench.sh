#!/usr/bin/env bash
# Speed report: for every shipped scenario, the real-time factor (median of
# repetitions), integrator steps, right-hand-side evaluations and stops per
# control tick, with the shipped integrator settings and with the reference
# (CVODE BDF stopped at every instant); then the runs per second of the
# quick mink study at --jobs 1 and 2. Prints Markdown tables.
#
#   bash scripts/bench.sh [--build DIR] [--repetitions N] [--no-study]
#
# Run it on a quiet machine: the figures are wall-clock medians. The
# repetitions of all benchmarks are interleaved in random order, so that a
# burst of load on a shared host slows one repetition of several
# benchmarks rather than every repetition of one.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build
reps=5
study=1
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --repetitions) reps="$2"; shift 2 ;;
    --no-study) study=0; shift ;;
    *) echo "bench.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
if [ ! -x "$build/bench/furrow_bench" ] || [ ! -x "$build/apps/furrow" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j2 --target furrow_bench furrow
fi

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "commit:  $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
echo

json="$(mktemp)"
trap 'rm -f "$json"' EXIT
"$build/bench/furrow_bench" \
  --benchmark_filter='BM_Scenario/.*/(default|reference_bdf)' \
  --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
  --benchmark_enable_random_interleaving=true \
  --benchmark_format=json --benchmark_out="$json" >/dev/null

python3 - "$json" <<'EOF'
import json, sys
data = json.load(open(sys.argv[1]))
rows = {}
for b in data["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    _, scenario, choice = b["run_name"].split("/")[:3]
    rows.setdefault(scenario, {})[choice] = b
print("| scenario | integrator | real-time factor | vs reference | steps/tick | rhs/tick | stops/tick | wall ms |")
print("|---|---|---:|---:|---:|---:|---:|---:|")
for scenario, r in sorted(rows.items()):
    ref = r.get("reference_bdf")
    for choice in ("default", "reference_bdf"):
        b = r.get(choice)
        if b is None:
            continue
        ratio = b["realtime_factor"] / ref["realtime_factor"] if ref else float("nan")
        name = "shipped" if choice == "default" else "BDF reference"
        print(f"| {scenario} | {name} | {b['realtime_factor']:,.0f} | {ratio:.1f}x | "
              f"{b['steps_per_tick']:.2f} | {b['rhs_per_tick']:.1f} | {b['stops_per_tick']:.2f} | "
              f"{b['real_time']:.2f} |")
EOF

if [ "$study" -eq 1 ]; then
  echo
  echo "| study | jobs | runs | wall s | runs/s |"
  echo "|---|---:|---:|---:|---:|"
  tmp="$(mktemp -d)"
  for jobs in 1 2; do
    start=$(date +%s.%N)
    "$build/apps/furrow" study config/studies/mink_tag_spacing_quick.yaml \
      --out "$tmp/j$jobs" --jobs "$jobs" --quiet
    end=$(date +%s.%N)
    runs=$(($(wc -l < "$tmp/j$jobs/runs.csv") - 1))
    python3 -c "w=$end-$start; print(f'| mink_tag_spacing_quick | $jobs | $runs | {w:.1f} | {$runs/w:.1f} |')"
  done
  if cmp -s "$tmp/j1/candidates.csv" "$tmp/j2/candidates.csv"; then
    echo
    echo "candidates.csv identical at jobs 1 and 2"
  else
    echo
    echo "candidates.csv DIFFERS between jobs 1 and 2" >&2
    rm -rf "$tmp"
    exit 1
  fi
  rm -rf "$tmp"
fi
