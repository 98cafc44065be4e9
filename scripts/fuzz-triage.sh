#!/usr/bin/env bash
# Each failing input a fuzzing campaign kept (scripts/fuzz-campaign.sh), rerun once through its
# target, one line each: the file, the failure (the sanitizer's or libFuzzer's report, or "no
# failure on rerun": a fixed one, or one that needs the fork run's state), the innermost frame
# outside the sanitizer and the C library, and the innermost frame of ours (solver/, apps/).
# A failure whose innermost frames are in libhdf5 is HDF5's (docs/fuzzing.md).
#
# Usage: scripts/fuzz-triage.sh TARGET [PREFIX]
#   TARGET  scene_toml, scene_set, snapshot or output
#   PREFIX  only the inputs whose names start so (crash-, leak-, timeout-, oom-)
# Environment:
#   GRT_FUZZ_BUILD  the fuzz preset's build folder (default build/fuzz)
set -uo pipefail

. "$(dirname "${BASH_SOURCE[0]}")/fuzz-target.sh"

REPORT='ERROR: [A-Za-z]+: [a-z-]+|runtime error: .*|fuzz target: .*|terminate called .*|libFuzzer: (timeout|out-of-memory)|deadly signal'
NOT_THE_CAUSE='libclang_rt|__asan|__sanitizer|__interceptor|malloc|calloc|realloc|strdup|operator new|fuzzer::|libc.so|in _start'
for input in "$ROOT/build/fuzz-artifacts/$TARGET/${2:-}"*; do
  [ -f "$input" ] || continue
  out=$(ASAN_OPTIONS=fast_unwind_on_malloc=0 timeout 20 "$FUZZER" -timeout=5 -rss_limit_mb=2048 "$input" 2>&1)
  kind=$(grep -m1 -oE "$REPORT" <<<"$out")
  frames=$(grep -E "^ +#[0-9]+ " <<<"$out")
  first=$(grep -vE "$NOT_THE_CAUSE" <<<"$frames" | head -1 | sed -E 's/^ +#[0-9]+ 0x[0-9a-f]+ //; s/ \(BuildId.*//' | cut -c1-120)
  ours=$(grep -E " in .* $ROOT/(solver|apps)/" <<<"$frames" | head -1 | sed -E 's/.* in ([^(]*).* ([^ ]*)$/\1 \2/' | cut -c1-120)
  echo "$(basename "$input") | ${kind:-no failure on rerun} | first: ${first:--} | ours: ${ours:--}"
done
