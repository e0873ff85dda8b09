#!/usr/bin/env bash
# Runs the libFuzzer harnesses of fuzz/ (one per reader of untrusted input)
# for SECONDS each, and prints how many inputs each executed.
#
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]
#   SECONDS  per target, default 600 (CI runs 30)
#   TARGET   some of: scenario_loader_fuzz study_loader_fuzz command_csv_fuzz
#            urdf_reader_fuzz lcm_decoders_fuzz event_log_fuzz
#            geojson_field_fuzz (default all)
#
# The harnesses are built in build-asan (clang-14, ASan + UBSan, FURROW_FUZZ;
# scripts/sanitizer_build.sh), configured here if needed. Each target's
# corpus is kept in $FURROW_FUZZ_DIR/corpus/<target> (default fuzz/work,
# ignored by git) and grows from run to run; the seeds (config/ and LCM logs
# recorded here by `furrow run --lcm-log`) are read from
# $FURROW_FUZZ_DIR/seeds/<target>, remade each run. A crash, leak, timeout
# (one input over 30 s; 120 s for a study) or escaped exception is written to $FURROW_FUZZ_DIR/crashes/<target>/ and
# makes the script exit 1 (after the other targets have run); reproduce it
# with build-asan/fuzz/<target> <file>. Logs: $FURROW_FUZZ_DIR/logs/.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/sanitizer_build.sh

seconds="${1:-600}"
if ! [[ "$seconds" =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: scripts/fuzz.sh [SECONDS] [TARGET...]" >&2
  exit 2
fi
shift $(( $# > 0 ? 1 : 0 ))
ALL=(scenario_loader_fuzz study_loader_fuzz command_csv_fuzz urdf_reader_fuzz
  lcm_decoders_fuzz event_log_fuzz geojson_field_fuzz)
targets=("$@")
if [ "${#targets[@]}" -eq 0 ]; then targets=("${ALL[@]}"); fi
for t in "${targets[@]}"; do
  if [[ ! " ${ALL[*]} " =~ " $t " ]]; then
    echo "fuzz.sh: unknown target '$t' (targets: ${ALL[*]})" >&2
    exit 2
  fi
done

work="${FURROW_FUZZ_DIR:-fuzz/work}"
mkdir -p "$work"
work="$(cd "$work" && pwd)"

t_build=$SECONDS
if [ ! -f build-asan/CMakeCache.txt ]; then
  furrow_configure_asan
fi
cmake --build build-asan -j2 --target fuzzers furrow
echo "fuzz.sh: harnesses built in $((SECONDS - t_build)) s"

# ---- seeds --------------------------------------------------------------
seeds="$work/seeds"
rm -rf "$seeds"
mkdir -p "$seeds"/{scenario_loader_fuzz,study_loader_fuzz,command_csv_fuzz,urdf_reader_fuzz,lcm_decoders_fuzz,event_log_fuzz,geojson_field_fuzz}
cp config/scenarios/*.yaml "$seeds/scenario_loader_fuzz/"
cp config/vehicles/*.yaml "$seeds/scenario_loader_fuzz/"
cp config/studies/*.yaml "$seeds/study_loader_fuzz/"
cp config/scenarios/data/*.csv "$seeds/command_csv_fuzz/"
cp config/vehicles/*.urdf "$seeds/urdf_reader_fuzz/"
cp config/fields/*.geojson "$seeds/geojson_field_fuzz/"
# Short recorded runs: in-process controllers, every contract channel the
# scenario uses (poses, encoders, tag edges, vision, ticks, commands,
# estimates, events).
furrow_sanitizer_env
for s in lego_tractor mink_feeding; do
  build-asan/apps/furrow run "config/scenarios/$s.yaml" --duration 2 \
    --out "$work/run_$s" --lcm-log "$seeds/event_log_fuzz/$s.lcmlog" --quiet
done
python3 fuzz/split_lcm_log.py "$seeds/lcm_decoders_fuzz" "$seeds"/event_log_fuzz/*.lcmlog

# Dictionaries: the keys of the shipped YAML files, the URDF's element and
# attribute names.
dicts="$work/dicts"
mkdir -p "$dicts"
grep -ohE '^[ -]*[a-z_0-9]+:' config/scenarios/*.yaml config/vehicles/*.yaml \
  config/studies/*.yaml | sed -E 's/^[ -]*//' | sort -u |
  awk '{ printf "\"%s\"\n", $0 }' > "$dicts/yaml.dict"
grep -ohE '<[a-z_]+|[a-z_]+="' config/vehicles/*.urdf | sort -u |
  sed 's/"/\\"/g' | awk '{ printf "\"%s\"\n", $0 }' > "$dicts/urdf.dict"
printf '"type"\n"Feature"\n"FeatureCollection"\n"features"\n"geometry"\n"Polygon"\n"coordinates"\n"properties"\n"name"\n"crs"\n"EPSG:25832"\n"EPSG:4326"\n"["\n"]"\n"{"\n"}"\n' \
  > "$dicts/json.dict"
printf '"t"\n"speed"\n"steer"\n"left_speed"\n"right_speed"\n"dispense_rate"\n"torque"\n","\n"\\x0a"\n"\\x22"\n"nan"\n"inf"\n"1e308"\n' \
  > "$dicts/csv.dict"

dict_of() {
  case "$1" in
    scenario_loader_fuzz|study_loader_fuzz) echo "-dict=$dicts/yaml.dict" ;;
    urdf_reader_fuzz) echo "-dict=$dicts/urdf.dict" ;;
    command_csv_fuzz) echo "-dict=$dicts/csv.dict" ;;
    geojson_field_fuzz) echo "-dict=$dicts/json.dict" ;;
  esac
}

# The time one input may take before it is a finding. LoadStudy loads the
# base scenario once per design and test value: a shipped study (a seed)
# takes 10-40 s under ASan on a busy two-core machine.
timeout_of() {
  case "$1" in
    study_loader_fuzz) echo 120 ;;
    *) echo 30 ;;
  esac
}

# ---- runs -----------------------------------------------------------------
mkdir -p "$work/logs"
failed=()
summary=()
for t in "${targets[@]}"; do
  corpus="$work/corpus/$t"
  crashes="$work/crashes/$t"
  mkdir -p "$corpus" "$crashes"
  log="$work/logs/$t.log"
  echo "fuzz.sh: $t for $seconds s (log: $log)"
  rc=0
  # shellcheck disable=SC2046
  build-asan/fuzz/"$t" -max_total_time="$seconds" -print_final_stats=1 \
    -timeout="$(timeout_of "$t")" -rss_limit_mb=2560 -max_len=65536 \
    -artifact_prefix="$crashes/" $(dict_of "$t") \
    "$corpus" "$seeds/$t" > "$log" 2>&1 || rc=$?
  # A run stopped by a finding prints no "Done": the counts may be missing.
  execs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" |
    grep -oE '[0-9]+$' | tail -1 || true)
  secs=$(grep -oE 'Done [0-9]+ runs in [0-9]+ second' "$log" |
    grep -oE 'in [0-9]+' | grep -oE '[0-9]+' | tail -1 || true)
  units=$(find "$corpus" -type f | wc -l)
  line="$(printf '%-22s %10s execs  %5s s  corpus %6s  %s' "$t" "${execs:-?}" \
    "${secs:-?}" "$units" "$([ "$rc" -eq 0 ] && echo ok || echo "FAILED (exit $rc)")")"
  echo "$line"
  summary+=("$line")
  if [ "$rc" -ne 0 ]; then
    failed+=("$t")
    tail -n 60 "$log" >&2
  fi
done

echo "fuzz.sh summary ($seconds s per target):"
printf '  %s\n' "${summary[@]}"
if [ "${#failed[@]}" -gt 0 ]; then
  echo "fuzz.sh: findings in ${failed[*]}: see $work/crashes/" >&2
  exit 1
fi
