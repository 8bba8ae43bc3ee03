#!/bin/sh
# Runs libFuzzer targets built in BUILD_DIR (cmake -DTPSMOOTH_FUZZ=ON).
#   run.sh BUILD_DIR replay TARGET...   each committed corpus and regression input once
#   run.sh BUILD_DIR SECONDS TARGET...  fuzz each target for SECONDS
# New inputs go to BUILD_DIR/corpus/TARGET (never into the repository); a
# crash leaves its input in BUILD_DIR/artifacts/TARGET/ and fails the run.
# Each target's full log is BUILD_DIR/fuzz-TARGET.log; one summary line each
# (executions, exec/s, coverage) is printed.
set -u
build=$1 mode=$2
shift 2
here=$(dirname "$0")
status=0
for target in "$@"; do
  bin=$build/bin/${target}_fuzz
  log=$build/fuzz-$target.log
  mkdir -p "$build/corpus/$target" "$build/artifacts/$target"
  # The readers see whole files; smoothing is kept to small programs.
  max_len=8192
  [ "$target" = smooth ] && max_len=4096
  common="-timeout=10 -rss_limit_mb=2048 -max_len=$max_len -artifact_prefix=$build/artifacts/$target/"
  # FUZZ_SEED fixes libFuzzer's mutation sequence (make test sets it, so a CI
  # run explores the same inputs as the run before it); unset: random.
  [ -n "${FUZZ_SEED:-}" ] && common="$common -seed=$FUZZ_SEED"
  # FUZZ_RUNS bounds the executions too: with the seed, make test's run is
  # the same sequence of inputs on every machine, however fast.
  [ -n "${FUZZ_RUNS:-}" ] && common="$common -runs=$FUZZ_RUNS"
  seeds="$here/corpus/$target"
  [ -d "$here/regressions/$target" ] && seeds="$seeds $here/regressions/$target"
  if [ "$mode" = replay ]; then
    # shellcheck disable=SC2046,SC2086
    "$bin" $common $(find $seeds -type f | sort) >"$log" 2>&1
    rc=$?
    summary="$(grep -c '^Executed ' "$log") inputs replayed"
  else
    # shellcheck disable=SC2086
    "$bin" "$build/corpus/$target" $seeds $common -max_total_time="$mode" -print_final_stats=1 >"$log" 2>&1
    rc=$?
    summary=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -n 1 | sed 's/^#\([0-9]*\)[[:space:]]*DONE */\1 runs, /')
  fi
  if [ $rc -eq 0 ]; then
    echo "fuzz $target: $summary"
  else
    echo "fuzz $target: FAILED (status $rc), input kept in $build/artifacts/$target/; log $log:"
    tail -n 40 "$log"
    status=1
  fi
done
exit $status
