# Sourced by scripts/sanitize.sh and scripts/fuzz.sh: how the sanitizer
# builds are configured, in one place.
#
# build-asan: clang-14, ASan + UBSan (-fno-sanitize-recover: undefined
#   behaviour aborts), -O1 -g, and libFuzzer's coverage instrumentation
#   (FURROW_FUZZ=ON): the same libraries serve the ctest run and the
#   harnesses in fuzz/.
# build-tsan: clang-14, ThreadSanitizer, -O1 -g, only the targets of the
#   threaded tests (scripts/sanitize.sh names them).
# Both build without MPI (FURROW_WITH_MPI=OFF): Open MPI's own allocations
# at start-up read as leaks and its uninstrumented shared-memory transport
# as races, and its code is not ours to fix. The sanitizer builds test the
# refusal of a build without MPI under mpirun instead; the MPI runner's
# tests run in the normal stage.

FURROW_SAN_CXX="${FURROW_SAN_CXX:-clang++-14}"

# furrow_configure_sanitizer <build dir> <sanitizers> [cmake args...]
furrow_configure_sanitizer() {
  local dir="$1" sanitizers="$2"
  shift 2
  local launcher=()
  if command -v ccache >/dev/null 2>&1; then
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  fi
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_COMPILER="$FURROW_SAN_CXX" \
    -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g -DNDEBUG" \
    -DFURROW_SANITIZE="$sanitizers" -DFURROW_BUILD_BENCHMARKS=OFF \
    -DFURROW_WITH_MPI=OFF \
    "${launcher[@]}" "$@"
}

furrow_configure_asan() {
  furrow_configure_sanitizer build-asan address,undefined -DFURROW_FUZZ=ON
}

# The sanitizers' run-time options. Leaks are errors; the suppressions name
# third-party frames only (scripts/sanitizers/*.supp says why each is there).
furrow_sanitizer_env() {
  local supp
  supp="$(pwd)/scripts/sanitizers"
  export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1:abort_on_error=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
  export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp"
}
