#!/usr/bin/env bash
# libFuzzer on the expression reader, the profile parser and the scene reader (tests/fuzz/),
# built with clang, AddressSanitizer and UndefinedBehaviorSanitizer in build-fuzz:
#   bash tools/fuzz.sh [SECONDS_PER_TARGET]     (default 60: the short run before each release)
# Seeds: the shipped profiles and scenes, their gap expressions, and every input that once was a
# finding (tests/fuzz/regressions/, replayed by `meson test` in every build). Inputs reach 256 KiB
# (-max_len): the deep nestings and long expressions that once overflowed the stack. A finding is
# written to build-fuzz/findings/TARGET/ and fails the run: add it to tests/fuzz/regressions/TARGET/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
export LSAN_OPTIONS="suppressions=$PWD/tools/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
if [ ! -f build-fuzz/build.ninja ]; then
  CC=clang CXX=clang++ meson setup build-fuzz -Dfuzzing=true -Db_sanitize=address,undefined -Db_lundef=false \
    -Dcpp_args="-fsanitize=fuzzer-no-link -fno-sanitize-recover=all"
fi
meson compile -C build-fuzz tests/fuzz_expression tests/fuzz_profile tests/fuzz_scene
status=0
for target in expression profile scene; do
  corpus=build-fuzz/corpus/$target findings=build-fuzz/findings/$target
  mkdir -p "$corpus" "$findings"
  case $target in
    expression) sed -n 's/^gap *= *//p' profiles/*.prof | while read -r e; do
                  printf '%s' "$e" > "$corpus/seed-$(printf '%s' "$e" | md5sum | cut -c1-12)"; done ;;
    profile) cp profiles/*.prof "$corpus/" ;;
    scene) cp profiles/*.scene "$corpus/" ;;
  esac
  echo "== fuzz_$target: $seconds s"
  if ! build-fuzz/tests/fuzz_$target "$corpus" "tests/fuzz/regressions/$target" -max_total_time="$seconds" \
       -timeout=20 -rss_limit_mb=4096 -max_len=262144 -artifact_prefix="$findings/" -print_final_stats=1 2>&1 |
       tee "build-fuzz/fuzz_$target.log" |
       grep -E '^(#[0-9]+ +DONE|stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY)'; then
    :
  fi
  if ls "$findings"/* > /dev/null 2>&1; then
    echo "fuzz_$target: findings in $findings"
    status=1
  fi
done
exit $status
