#!/usr/bin/env bash
# Compares what two builds of Furrow write for every shipped scenario and for
# a small study: trace.csv byte for byte, and summary.json value for value
# (as JSON, layout aside) once the fields that measure wall-clock time are
# removed. A refactoring that must not change behaviour passes this with 0
# differences.
#
#   scripts/compare_outputs.sh REF [NEW_FURROW]
#
# REF is a git revision, built in a temporary worktree (Release, Ninja), or
# the path of a furrow binary already built from it.
# NEW_FURROW is the binary to compare against it (default build/apps/furrow).
# Exit 0 when every output matches, 1 when one differs, 2 on a usage error.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
if [[ $# -lt 1 || $# -gt 2 ]]; then
  echo "usage: scripts/compare_outputs.sh REF [NEW_FURROW]" >&2
  exit 2
fi
ref=$1
new=$(realpath "${2:-build/apps/furrow}")
work=$(mktemp -d /tmp/furrow-compare.XXXXXX)
trap 'git -C "$root" worktree remove --force "$work/src" >/dev/null 2>&1 || true; rm -rf "$work"' EXIT

if [[ -x "$ref" && -f "$ref" ]]; then
  old=$(realpath "$ref")
else
  git worktree add --detach "$work/src" "$ref" >/dev/null
  cmake -S "$work/src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DFURROW_BUILD_TESTS=OFF >/dev/null
  cmake --build "$work/build" -j2 --target furrow >/dev/null
  old="$work/build/apps/furrow"
fi

# The summary as canonical JSON (sorted keys, one value per line), without
# the fields that measure the wall clock: two summaries compare equal when
# they hold the same values, however they are laid out.
strip_timing() {
  python3 - "$1" <<'PY'
import json, re, sys
timing = re.compile(r"^(wall_time_s|realtime_factor|achieved_factor|lateness_[a-z_]+|busy_[a-z_]+|elapsed_[a-z_]+|runs_per_s)$")
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if not timing.match(k)}
    if isinstance(v, list):
        return [strip(x) for x in v]
    if isinstance(v, int) and not isinstance(v, bool):
        return float(v)  # 2 and 2.0 are the same number
    return v
print(json.dumps(strip(json.load(open(sys.argv[1], encoding="utf-8"))), indent=1, sort_keys=True))
PY
}

fail=0
compare_dir() {  # name old_dir new_dir
  local name=$1 a=$2 b=$3 f differs=0
  for f in $(cd "$a" && find . -type f | sort); do
    if [[ ! -f "$b/$f" ]]; then
      echo "DIFF $name: $f missing from the new output"; differs=1; continue
    fi
    case "$f" in
      *summary.json)
        if ! diff -q <(strip_timing "$a/$f") <(strip_timing "$b/$f") >/dev/null; then
          echo "DIFF $name: $f"; diff <(strip_timing "$a/$f") <(strip_timing "$b/$f") | head -10 || true; differs=1
        fi ;;
      *runs.csv) ;;  # holds wall times per run; candidates and summary say the rest
      *)
        if ! cmp -s "$a/$f" "$b/$f"; then
          echo "DIFF $name: $f"; differs=1
        fi ;;
    esac
  done
  if [[ $differs -eq 0 ]]; then echo "same $name"; else fail=1; fi
  return 0
}

for sc in config/scenarios/*.yaml; do
  name=$(basename "$sc" .yaml)
  (cd "$root" && "$old" run "$sc" --out "$work/old/$name" >/dev/null 2>&1) || true
  (cd "$root" && "$new" run "$sc" --out "$work/new/$name" >/dev/null 2>&1) || true
  compare_dir "$name" "$work/old/$name" "$work/new/$name"
done

# A small study: CG shift by speed of the ASuBot, refined, over two
# frictions (the shape of config/studies/asubot_speed_cg.yaml, smaller).
cat > "$work/study.yaml" <<EOF
name: compare_study
scenario: $root/config/scenarios/asubot_route.yaml
seed: 1
design:
  - {name: cg_shift_back_m, path: cg_shift_back_m, range: {min: 0.0, max: 0.4, step: 0.4}}
  - {name: speed_mps, path: controller.cruise_speed_mps, range: {min: 1.4, max: 2.0, step: 0.3}}
test_set:
  product:
    - {name: friction, path: terrain.default_friction, values: [0.55, 0.7]}
criterion:
  constraints:
    - {metric: xte_max_m, le: 0.3}
    - {metric: route_complete, ge: 1}
  cost: {metric: xte_max_m}
  over_test_set: max
search: {method: refine, parameters: [speed_mps], levels: 1}
tables:
  - {x: cg_shift_back_m, y: speed_mps, file: speed_schedule.yaml}
EOF
if "$old" study "$work/study.yaml" --out "$work/old/study" --jobs 2 >/dev/null 2>&1; then
  "$new" study "$work/study.yaml" --out "$work/new/study" --jobs 2 >/dev/null 2>&1 || true
  compare_dir study "$work/old/study" "$work/new/study"
else
  echo "note: the reference build could not run the comparison study; skipped"
fi

if [[ $fail -ne 0 ]]; then
  echo "outputs differ"
  exit 1
fi
echo "all outputs identical (timing fields aside)"
