#!/usr/bin/env bash
# Builds a small sanitizer tree of the simulator (sim, io, cli) and the core test executables
# and runs them; a ctest test of the main build (tests/reliability/CMakeLists.txt).
#   run_sanitized_tests.sh asan SOURCE_DIR BUILD_DIR   AddressSanitizer + UBSan
#   run_sanitized_tests.sh tsan SOURCE_DIR BUILD_DIR   ThreadSanitizer, threaded force loop
# Any sanitizer report fails the test (halt_on_error), and so does any failing test.
set -euo pipefail
mode=$1 src=$2 build=$3
jobs=${GRANULAR_SANITIZER_JOBS:-2}
here=$(cd "$(dirname "$0")" && pwd)
case $mode in
  asan)
    flags=(-DGRANULAR_SANITIZE=ON)
    # The simulator core, the file format, the protocols, the energy balance and the
    # reliability tests that drive the (sanitized) binary: bad files, full disk, SIGKILL.
    # (Determinism is left to the Release tests: it compares thread counts, which TSan covers.)
    wanted=(test_kill_run test_bad_files test_protocol test_restart test_full_disk test_energy_balance
            test_io test_sim_collision test_sim_friction test_sim_momentum test_sim_kernel
            test_sim_lees_edwards test_sim_sllod test_sim_sweep test_sim_observables test_sim_initial_state test_sim_config
            test_sim_block_average)
    export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1
    export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
    export LSAN_OPTIONS="suppressions=$here/lsan.supp:print_suppressions=0"
    ;;
  tsan)
    flags=(-DGRANULAR_TSAN=ON)
    # The threaded force loop, the threaded step (one parallel region per step) and the
    # threaded exact restart.
    wanted=(test_sim_kernel test_sim_threads test_restart)
    export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:ignore_noninstrumented_modules=1:suppressions=$here/tsan.supp"
    # GCC's libgomp synchronises its barriers with futexes TSan cannot see, so every
    # parallel region would report false races. LLVM's OpenMP runtime with its TSan tool
    # (Archer, Debian package libomp-14-dev) tells TSan about them: build with clang.
    archer=/usr/lib/llvm-14/lib/libarcher.so
    if [ -f "$archer" ] && command -v clang++ > /dev/null; then
      flags+=(-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++)
      export OMP_TOOL_LIBRARIES=$archer ARCHER_OPTIONS=verbose=1
    else
      echo "granular tsan: libomp-14-dev (Archer) missing; ThreadSanitizer cannot see libgomp's barriers" >&2
      exit 1
    fi
    ;;
  *) echo "usage: $0 asan|tsan SOURCE_DIR BUILD_DIR" >&2; exit 2 ;;
esac
start=$(date +%s)
# -O1 with line tables only: a third of -O2 -g's compile time, and the sanitizers still
# report file:line. Assertions stay on (no -DNDEBUG). Only the simulator and the cli.
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${flags[@]}" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DGRANULAR_SKIP_PARTS="analysis;render;farm;figures" -DGRANULAR_WITH_RENDER=OFF -DGRANULAR_WITH_MPI=OFF > "$build.configure.log"
# Only the targets that exist in this tree (tests/sim grows over time).
available=$(cmake --build "$build" --target help | sed -n 's/^\.\.\. \([A-Za-z0-9_]*\).*/\1/p')
targets=()
for t in "${wanted[@]}"; do
  if grep -qx "$t" <<<"$available"; then targets+=("$t"); fi
done
echo "granular $mode: building ${targets[*]}"
cmake --build "$build" -j "$jobs" --target "${targets[@]}" > "$build.build.log" 2>&1 || { tail -50 "$build.build.log"; exit 1; }
built=$(date +%s)
echo "granular $mode: built in $((built - start)) s"
# The tests run $jobs at a time (they use separate work directories, as under ctest -j),
# longest first; each one's log is build/<test>.log.
run_one() {
  local t=$1 exe t0
  exe=$(find "$build/tests" -type f -name "$t" -perm -u+x | head -1)
  [ -n "$exe" ] || { echo "granular $mode: $t not found"; echo 1 > "$build/$t.status"; return; }
  t0=$(date +%s)
  # The tests CI leaves out (ctest -LE slow) are left out here too.
  if "$exe" --gtest_brief=1 --gtest_filter="${GRANULAR_SANITIZER_FILTER:--*Slow*}" > "$build/$t.log" 2>&1; then
    echo "granular $mode: $t passed ($(( $(date +%s) - t0 )) s)"
    echo 0 > "$build/$t.status"
  else
    echo "granular $mode: $t FAILED"; tail -60 "$build/$t.log"
    echo 1 > "$build/$t.status"
  fi
}
for t in "${targets[@]}"; do
  rm -f "$build/$t.status"
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  run_one "$t" &
done
wait
status=0
for t in "${targets[@]}"; do
  [ "$(cat "$build/$t.status" 2>/dev/null)" = 0 ] || status=1
done
echo "granular $mode: total $(( $(date +%s) - start )) s"
exit $status
