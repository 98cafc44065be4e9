#!/bin/bash
# The command line without a usable device (ctest: cli.*). Usage: cli_without_device.sh CASE GRT_KOKKOS
#
# KOKKOS_NUM_THREADS=not-a-number makes every start of Kokkos fail (Kokkos 3.4 throws, 4.x
# aborts), so a command that works under it never started Kokkos. A copy of the executable
# without the device module beside it is a machine whose device part cannot load (a CUDA build
# without libcuda.so.1).
set -u
case_name=$1
grt_kokkos=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }
no_kokkos() { KOKKOS_NUM_THREADS=not-a-number "$@"; }

case $case_name in
  kokkos_fails)
    # The lever works: a command that needs Kokkos fails under it.
    no_kokkos "$grt_kokkos" run --set time.end_s=0.001 -o "$work/x.h5" && fail "run succeeded without Kokkos"
    [ -e "$work/x.h5" ] && fail "run wrote an output without Kokkos"
    ;;
  help_version_analyze)
    no_kokkos "$grt_kokkos" --help > "$work/help" || fail "--help"
    grep -q "Subcommands:" "$work/help" || fail "--help prints no subcommands"
    no_kokkos "$grt_kokkos" run --help > "$work/run-help" || fail "run --help"
    no_kokkos "$grt_kokkos" --version | grep -q "^grt-kokkos [0-9]" || fail "--version"
    # A small run (Kokkos works here), then its analysis without Kokkos.
    "$grt_kokkos" run --set cell.width_m=0.004 --set cell.height_m=0.005 --set grains.count=300 \
      --set time.end_s=0.002 --set output.frame_interval_s=0.001 -o "$work/small.h5" > /dev/null 2>&1 ||
      fail "the small run failed"
    no_kokkos "$grt_kokkos" analyze "$work/small.h5" || fail "analyze"
    [ -s "$work/small.csv" ] || fail "analyze wrote no CSV"
    ;;
  info_without_device)
    cp "$grt_kokkos" "$work/" || fail "copy"
    "$work/grt-kokkos" info > "$work/info" || fail "info exits non-zero"
    cat "$work/info"
    for key in "grt-kokkos:" "git revision:" "Kokkos:" "backends:" "precision:"; do
      grep -q "^$key  *[^ ]" "$work/info" || fail "info says no '$key'"
    done
    grep -q "^device:  *unavailable: cannot load the device part: .*grt-kokkos-device.so" "$work/info" ||
      fail "info does not say why the device is unavailable"
    ;;
  run_without_device)
    cp "$grt_kokkos" "$work/" || fail "copy"
    (cd "$work" && ./grt-kokkos run 2> stderr)
    status=$?
    cat "$work/stderr"
    [ "$status" -eq 2 ] || fail "run exits $status, not 2"
    [ "$(wc -l < "$work/stderr")" -eq 1 ] || fail "run says more than one line"
    grep -q "^error: run needs a device: " "$work/stderr" || fail "run does not say that it needs a device"
    [ -e "$work/default.h5" ] && fail "run wrote an output"
    ;;
  *) fail "unknown case $case_name" ;;
esac
exit 0
