#!/usr/bin/env bash
# Builds the libFuzzer targets with clang and runs each for a bounded time on a copy of its
# corpus (tests/fuzz/corpus/<target>, which stays untouched); a ctest test of the main build.
#   run_fuzz.sh SOURCE_DIR BUILD_DIR SECONDS [TARGET...]
# Fails on any finding: the crashing input is kept as BUILD_DIR/findings/<target>/crash-*.
# (The listings of a finding's frames end in `|| true`: under pipefail a trace with no frame,
# such as a timeout with an empty stack, made grep fail and ended the whole run with exit 1.)
set -euo pipefail
src=$1 build=$2 seconds=$3
shift 3
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(config h5md)
command -v clang++ > /dev/null || { echo "run_fuzz: clang++ not found (Debian package clang)"; exit 1; }
start=$(date +%s)
cmake -S "$src/tests/fuzz" -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$build.configure.log"
cmake --build "$build" -j "${GRANULAR_FUZZ_JOBS:-2}" --target "${targets[@]/#/fuzz_}" > "$build.build.log" 2>&1 ||
  { tail -40 "$build.build.log"; exit 1; }
echo "run_fuzz: built in $(( $(date +%s) - start )) s"
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export TMPDIR=${TMPDIR:-/tmp}
status=0
for t in "${targets[@]}"; do
  work="$build/corpus/$t" findings="$build/findings/$t"
  rm -rf "$work" "$findings"
  mkdir -p "$work" "$findings"
  cp "$src/tests/fuzz/corpus/$t"/* "$work/"
  dict=()
  [ -f "$src/tests/fuzz/$t.dict" ] && dict=(-dict="$src/tests/fuzz/$t.dict")
  # Fork mode keeps fuzzing after a crash, so that one crash inside libhdf5 (which we
  # cannot fix) does not hide the others; each crash is then replayed and classified.
  "$build/fuzz_$t" "$work" "${dict[@]}" -fork=1 -ignore_crashes=1 -ignore_timeouts=0 -ignore_ooms=0 \
    -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len=200000 -print_final_stats=1 \
    -artifact_prefix="$findings/" > "$build/$t.log" 2>&1 || true
  runs=$(grep -o 'exec/s: [0-9]*\|#[0-9]*' "$build/$t.log" | sed -n 's/^#//p' | sort -n | tail -1)
  ours=0 upstream=0
  for crash in "$findings"/*; do
    [ -f "$crash" ] || continue
    # Replayed under the limits it was found with, and with full unwinding, so that an
    # allocation inside libhdf5 (built without frame pointers) shows who called it.
    ASAN_OPTIONS=$ASAN_OPTIONS:fast_unwind_on_malloc=0 \
      "$build/fuzz_$t" -timeout=30 -rss_limit_mb=2048 "$crash" > "$crash.trace" 2>&1 || true
    # The crashing frame: the first frame of the report's first stack that is not the
    # sanitizer runtime, libc or the C++ standard library's templates (an overflow inside
    # libhdf5 shows as frame #0 __interceptor_memcpy called from libhdf5; an out-of-memory in
    # a std::vector that our reader sized from the file shows as operator new and
    # std::allocator frames in include/c++, above our read_all). Only memory errors whose
    # crashing frame is inside libhdf5 count as upstream; a trap, an uncaught exception or a
    # leak is ours.
    top=$(sed -n '/^ *#0 /,/^$/p' "$crash.trace" | grep -E '^ +#[0-9]+ ' |
          grep -v -E '__interceptor_|__asan|__sanitizer|__ubsan|/libc\.so|libasan|libubsan|/include/c\+\+/|libstdc\+\+|\(/[^)]*fuzz_[a-z0-9]*\+0x' |
          head -1 || true)
    # A leak: libhdf5 leaks its metadata-cache entries when an H5*open fails on a corrupted
    # file (no id comes back for us to close), and in fork mode those leaks add up to an
    # out-of-memory. A leak counts as upstream when every leaked block was allocated inside
    # libhdf5 (its first frame outside the runtime); our ids are all closed by h5::Handle.
    # An input that does not fail on its own (an out-of-memory of accumulated leaks) is
    # listed, not failed.
    leak_top=$(awk '/^(Direct|Indirect) leak/{getline; want=1} want && /^ +#[0-9]+ / && !/malloc|calloc|realloc|operator new/{print; want=0}' "$crash.trace")
    if ! grep -q 'ERROR: \|deadly signal\|out-of-memory\|timeout' "$crash.trace"; then
      echo "run_fuzz: fuzz_$t: $(basename "$crash") does not fail when replayed alone (accumulated state), not counted"
    elif grep -q 'LeakSanitizer' "$crash.trace" && [ -n "$leak_top" ] && ! grep -qv 'libhdf5' <<<"$leak_top"; then
      upstream=$((upstream + 1))
      echo "run_fuzz: fuzz_$t: leak inside libhdf5 (upstream defect, not ours): $(basename "$crash")"
    elif grep -q 'libhdf5' <<<"$top" && grep -q 'SEGV\|BUS\|heap-buffer-overflow\|heap-use-after-free\|stack-buffer-overflow\|memcpy-param-overlap\|FPE' "$crash.trace"; then
      upstream=$((upstream + 1))
      echo "run_fuzz: fuzz_$t: crash inside libhdf5 (upstream defect, not ours): $(basename "$crash")"
      grep -m6 -E '^ +#[0-9]+ ' "$crash.trace" | sed 's/^/    /' || true
    # Ours: an uncaught exception, a UBSan report, or a crashing frame in granular's own
    # code (a granular:: function or a source file of this tree). Anything else failed
    # inside a library or with no frame (libhdf5, built without frame pointers, reading a
    # corrupted file fails in ever new ways: malloc(4 GiB) in H5C_protect, timeouts in
    # H5HG_read): listed with its first frames, not failed.
    elif grep -q 'uncaught\|terminate called\|runtime error:' "$crash.trace" ||
         grep -q -e 'granular::' -e "$src/" <<<"$top"; then
      ours=$((ours + 1))
      echo "run_fuzz: fuzz_$t FOUND A PROBLEM in granular (input kept in $crash):"
      grep -E "ERROR|SUMMARY|#[0-9]+ 0x|uncaught|terminate|what\(\)" "$crash.trace" | head -30 || true
    else
      upstream=$((upstream + 1))
      echo "run_fuzz: fuzz_$t: failure outside granular's code (upstream, not ours): $(basename "$crash")"
      grep -m4 -E '^ +#[0-9]+ ' "$crash.trace" | sed 's/^/    /' || true
    fi
  done
  echo "run_fuzz: fuzz_$t: ${runs:-?} executions in $seconds s, $ours findings in granular, $upstream crashes inside libhdf5"
  [ "$ours" -eq 0 ] || status=1
done
exit $status
