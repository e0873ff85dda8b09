#!/usr/bin/env bash
# The sanitizer stages of CI (`scripts/test.sh --sanitize` runs both):
#
#   asan  clang-14 build with AddressSanitizer + UndefinedBehaviorSanitizer
#         (build-asan) and the whole ctest suite on it, leaks included. The
#         tests that count allocations skip themselves (the sanitizer owns
#         malloc); the two packaging checks (cmake_find_package_consumer,
#         cmake_control_only_build) are left to the normal stage: they
#         configure and build projects of their own with the default
#         compiler, which tests packaging, not code.
#   tsan  clang-14 build with ThreadSanitizer (build-tsan) of only what the
#         threaded tests need, and those tests: the task pool, the study,
#         the LCM bridge, event log and messages, the controller node,
#         replay, software in the loop, and `furrow study --jobs`.
#
# Usage: scripts/sanitize.sh [asan|tsan|all]   (default all)
# Assumes the packages of scripts/install_deps.sh and the multicast route
# (scripts/test.sh sets both up). Prints each stage's build and test time.
# A test without a TIMEOUT of its own gets 3000 s (ctest's default is
# 1500 s): the sanitizers slow everything down two to ten times.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/sanitizer_build.sh

stage="${1:-all}"
case "$stage" in
  asan|tsan|all) ;;
  *) echo "usage: scripts/sanitize.sh [asan|tsan|all]" >&2; exit 2 ;;
esac

TSAN_TESTS=(dse_task_pool_test dse_study_test lcm_lcm_bridge_test
  lcm_contract_messages_test lcm_message_catalog_test lcm_message_fields_test
  lcm_event_log_test deploy_controller_node_test deploy_replay_test
  deploy_software_in_the_loop_test apps_furrow_study_cli_test)

minutes() {
  awk -v s="$1" 'BEGIN { printf "%.1f min", s / 60 }'
}

run_asan() {
  local t0 t1 t2
  t0=$SECONDS
  furrow_configure_asan
  cmake --build build-asan -j2
  t1=$SECONDS
  furrow_sanitizer_env
  # The Python package's tests (python.*) compare the venv's GCC-built
  # module with the furrow under test bit for bit; they run in the main
  # stage (scripts/test.sh), not against this clang build.
  (cd build-asan && ctest --output-on-failure -j2 --timeout 3000 \
    -E '^(cmake_(find_package_consumer|control_only_build)|python\..*)$')
  t2=$SECONDS
  echo "sanitize asan: build $(minutes $((t1 - t0))), ctest $(minutes $((t2 - t1)))"
}

run_tsan() {
  local t0 t1 t2 regex
  t0=$SECONDS
  furrow_configure_sanitizer build-tsan thread
  # furrow: the CLI the study and bridge tests run.
  cmake --build build-tsan -j2 --target furrow "${TSAN_TESTS[@]}"
  t1=$SECONDS
  furrow_sanitizer_env
  regex="^($(IFS='|'; echo "${TSAN_TESTS[*]}"))\\."
  # clang-14's TSan maps its shadow memory for at most 28 bits of mmap
  # randomisation ("unexpected memory mapping" on kernels set higher): run
  # without address randomisation there.
  local norandom=()
  if [ "$(cat /proc/sys/vm/mmap_rnd_bits 2>/dev/null || echo 28)" -gt 28 ]; then
    norandom=(setarch "$(uname -m)" -R)
  fi
  (cd build-tsan && "${norandom[@]}" ctest --output-on-failure -j2 \
    --timeout 3000 -R "$regex")
  t2=$SECONDS
  echo "sanitize tsan: build $(minutes $((t1 - t0))), ctest $(minutes $((t2 - t1)))"
}

if [ "$stage" = asan ] || [ "$stage" = all ]; then run_asan; fi
if [ "$stage" = tsan ] || [ "$stage" = all ]; then run_tsan; fi
