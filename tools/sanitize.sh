#!/usr/bin/env bash
# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer (gcc), in build-asan:
#   bash tools/sanitize.sh [MESON TEST ARGS...]
# Any report fails the run (UBSan does not recover); LeakSanitizer ignores only the libraries'
# static allocations (tools/sanitizers/lsan.supp). Run-time kernels are compiled without
# sanitizers and loaded into the instrumented process.
set -euo pipefail
cd "$(dirname "$0")/.."
export LSAN_OPTIONS="suppressions=$PWD/tools/sanitizers/lsan.supp:print_suppressions=0"
# two-frame allocation stacks (enough for the suppressions) and a small quarantine: CLN allocates
# for every number, and storing deeper stacks took 3/4 of the time (perf: StackDepot::Put)
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:check_initialization_order=1"
ASAN_OPTIONS+=":malloc_context_size=2:quarantine_size_mb=32"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# UBSan's vptr check is left out: it looks up the dynamic type of every polymorphic object at each
# member call, every GiNaC expression operation (the exact tests ran 15x slower with it); the
# other UBSan checks and all of ASan stay on.
args="['-fno-sanitize-recover=all', '-fno-sanitize=vptr']"
if [ ! -f build-asan/build.ninja ]; then
  meson setup build-asan -Db_sanitize=address,undefined -Db_lundef=false -Dcpp_args="$args"
else
  meson configure build-asan -Dcpp_args="$args"
fi
meson compile -C build-asan
# CLN's exact arithmetic is several times slower under the sanitizers. The Python module test and
# the install test load the instrumented library into uninstrumented programs (CPython, a consumer
# built against the installed headers): the sanitizers' runtimes are preloaded for them (they must
# come first), LeakSanitizer off there (CPython does not free its own allocations at exit).
tests=("$@")
[ ${#tests[@]} -gt 0 ] ||
  mapfile -t tests < <(meson test -C build-asan --list 2>/dev/null | grep -E "^[A-Za-z0-9_.-]+$")
others=() preloaded=()
for t in "${tests[@]}"; do
  case $t in python | install) preloaded+=("$t") ;; *) others+=("$t") ;; esac
done
status=0
[ ${#others[@]} -eq 0 ] || meson test -C build-asan --print-errorlogs --timeout-multiplier 8 "${others[@]}" || status=1
if [ ${#preloaded[@]} -gt 0 ]; then
  LD_PRELOAD="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libubsan.so)" \
    ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" \
    meson test -C build-asan --print-errorlogs --timeout-multiplier 8 "${preloaded[@]}" || status=1
fi
exit $status
