#!/usr/bin/env bash
# The long checks of the reliability issue, run by .ci/run after the README's set-up and test
# commands (docs/RELIABILITY.md):
#   1. an AddressSanitizer + UBSan tree (build/asan, GCC, -O1) of the simulator, the file
#      format and the cli, running the sim, io, protocol, energy and reliability tests;
#   2. a ThreadSanitizer tree (build/tsan, clang + LLVM OpenMP with Archer) running the
#      threaded force loop and the threaded exact restart;
#   3. each libFuzzer target (build/fuzz, clang) for GRANULAR_FUZZ_SECONDS (default 30) on a
#      copy of its corpus in tests/fuzz/corpus/.
# All three run even when one fails; the exit status is non-zero if any sanitizer reported,
# any test failed or a fuzzer found a crash in granular's code (crashes inside libhdf5 are
# listed, not failed: docs/RELIABILITY.md). Each step prints its time.
# Usage: .ci/checks.sh [asan|tsan|fuzz ...]   (default: all three; the trees go under
# GRANULAR_CHECKS_DIR, default build/)
set -uo pipefail
cd "$(dirname "$0")/.."
src=$PWD
seconds=${GRANULAR_FUZZ_SECONDS:-30}
trees=${GRANULAR_CHECKS_DIR:-$src/build}
mkdir -p "$trees"
steps=("$@")
[ ${#steps[@]} -gt 0 ] || steps=(asan tsan fuzz)
failed=()
start=$(date +%s)
for step in "${steps[@]}"; do
  t0=$(date +%s)
  case $step in
    asan | tsan) tests/reliability/run_sanitized_tests.sh "$step" "$src" "$trees/$step" ;;
    fuzz) tests/fuzz/run_fuzz.sh "$src" "$trees/fuzz" "$seconds" ;;
    *) echo "checks: unknown step $step (asan, tsan, fuzz)" >&2; exit 2 ;;
  esac
  rc=$?
  echo "checks: $step $([ $rc -eq 0 ] && echo passed || echo FAILED) in $(( $(date +%s) - t0 )) s"
  [ $rc -eq 0 ] || failed+=("$step")
done
echo "checks: total $(( $(date +%s) - start )) s"
if [ ${#failed[@]} -gt 0 ]; then
  echo "checks: FAILED: ${failed[*]}"
  exit 1
fi
echo "checks: all passed"
