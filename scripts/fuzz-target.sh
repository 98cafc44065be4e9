# Sourced by scripts/fuzz-campaign.sh and scripts/fuzz-triage.sh, after `set -uo pipefail`, with
# their arguments: prints the calling script's header comment for -h/--help (exit 0) or a TARGET
# that is none of the four (exit 2); else sets ROOT (the source tree), TARGET and FUZZER (its
# libFuzzer binary in GRT_FUZZ_BUILD, default build/fuzz), and exits 2 if that is not built.
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
usage() { sed -n '2,/^set -uo/{/^set -uo/d;s/^# \{0,1\}//;p}' "$0"; }
case ${1:-} in
  -h | --help) usage; exit 0 ;;
  scene_toml | scene_set | snapshot | output) ;;
  *) usage >&2; exit 2 ;;
esac
TARGET=$1
FUZZER=$(realpath -m "${GRT_FUZZ_BUILD:-$ROOT/build/fuzz}")/tests/fuzz/fuzz_$TARGET
[ -x "$FUZZER" ] || { echo "error: no $FUZZER: build it with cmake --workflow --preset fuzz (scripts/setup.sh --fuzz first)" >&2; exit 2; }
