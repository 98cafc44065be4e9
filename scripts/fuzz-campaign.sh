#!/usr/bin/env bash
# A fuzzing campaign of one reader's libFuzzer target (docs/fuzzing.md), built by the fuzz preset
# (`cmake --workflow --preset fuzz`). What it finds is kept in build/fuzz-corpus/TARGET (the
# inputs that reached new code; a second campaign resumes from them) and
# build/fuzz-artifacts/TARGET (each input that failed: crash-*, leak-*, timeout-*, oom-*). The
# seed corpus tests/fuzz/corpus/TARGET is read, never written. The HDF5 targets (snapshot,
# output) run in fork mode on every core and go on past a failure: their byte mutations soon meet
# defects of HDF5 itself, which would stop a plain run at the first. The scene targets stop at
# their first failure (ours, or toml++'s, which they compile in). Prints libFuzzer's log, then one line: the target,
# the executions, the seconds, the coverage (edges and features) and the failures kept.
#
# Usage: scripts/fuzz-campaign.sh TARGET [SECONDS] [libFuzzer option ...]
#   TARGET   scene_toml, scene_set, snapshot or output
#   SECONDS  how long to fuzz (default 3600)
# Environment:
#   GRT_FUZZ_BUILD  the fuzz preset's build folder (default build/fuzz)
set -uo pipefail

. "$(dirname "${BASH_SOURCE[0]}")/fuzz-target.sh"
SECONDS_TO_FUZZ=${2:-3600}
shift $(($# < 2 ? $# : 2))
[[ $SECONDS_TO_FUZZ =~ ^[0-9]+$ ]] || { echo "error: SECONDS must be a whole number, not '$SECONDS_TO_FUZZ'" >&2; exit 2; }
FOUND=$ROOT/build/fuzz-corpus/$TARGET
ARTIFACTS=$ROOT/build/fuzz-artifacts/$TARGET
mkdir -p "$FOUND" "$ARTIFACTS" || exit 2

READ=("$ROOT/tests/fuzz/corpus/$TARGET")
MODE=()
case $TARGET in
  scene_toml) READ+=("$ROOT/scenes" "$ROOT/scenes/scale-series") ;;
  # -mutate_depth=1: the custom mutator (tests/fuzz/hdf5_mutator.cpp) reads its input through HDF5,
  # which no timeout covers; so it only ever mutates inputs the target has read within its
  # timeout. Stacked on a byte mutation, it met HDF5's endless loop on a corrupted global heap
  # (H5HG_read) and hung the campaign.
  snapshot | output) MODE=(-fork="$(nproc)" -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 -mutate_depth=1) ;;
esac

LOG=$(mktemp)
trap 'rm -f "$LOG"' EXIT
"$FUZZER" -max_total_time="$SECONDS_TO_FUZZ" -timeout=1 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$ARTIFACTS/" "${MODE[@]}" "$@" "$FOUND" "${READ[@]}" 2>&1 | tee "$LOG"
STATUS=${PIPESTATUS[0]}

# A plain run ends with its final stats; a fork run only with its last status line.
EXECS=$(grep -h "stat::number_of_executed_units" "$LOG" | awk '{s += $2} END {print s + 0}')
[ "$EXECS" = 0 ] && EXECS=$(grep -o "^#[0-9]*" "$LOG" | tail -1 | tr -d '#')
COVERAGE=$(grep -o "cov: [0-9]* ft: [0-9]*" "$LOG" | tail -1)
KEPT=$(find "$ARTIFACTS" -type f | wc -l)
echo "fuzz-campaign: $TARGET: ${EXECS:-0} executions in $SECONDS_TO_FUZZ s, ${COVERAGE:-no coverage line}," \
  "$KEPT failing inputs in $ARTIFACTS (exit status $STATUS)"
exit "$STATUS"
