#!/usr/bin/env bash
# One command for a machine with an NVIDIA GPU: builds a CUDA Kokkos from a Kokkos source tree
# (scripts/setup.sh --cuda) and grt-kokkos (the cuda preset, all cores), then runs the whole test
# suite on CUDA, a determinism check (the same short run twice, bit for bit, and twice with
# friction; and against an OpenMP build, within tolerances, if build/release has one), the
# built-in and the paper scene (seconds per step per phase), grt-bench-simulation and the kernel
# benchmarks (GB/s against the triad measured on the same device), and writes one report:
# report.txt and report.json.
# Nothing is downloaded (setup.sh installs only missing Debian packages; have them installed).
# About 10 minutes on 16 cores and one H100. A step that fails is recorded and the report still
# written; without a usable GPU the check stops after the build, at the first step that needs it.
#
# Usage: KOKKOS_SOURCE_DIR=/path/to/kokkos scripts/gpu-check.sh [output folder]
#   (default output folder: gpu-check-<UTC date and time>)
# Environment:
#   KOKKOS_SOURCE_DIR  the Kokkos source tree (required unless Kokkos_ROOT is given)
#   Kokkos_ROOT        use this CUDA Kokkos install instead of building one
#   GRT_KOKKOS_ARCH    passed to setup.sh (default: the GPU's compute capability)
#   GRT_GPU_CHECK_PAPER_S  time limit of the paper scene's run, packing included (default 150)
set -uo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
OUT=$(realpath -m "${1:-gpu-check-$(date -u +%Y%m%d-%H%M%S)}")
PAPER_LIMIT_S=${GRT_GPU_CHECK_PAPER_S:-150}
BUILD=$ROOT/build/cuda
BIN=$BUILD/bin
PYTHON=/usr/bin/python3
mkdir -p "$OUT" || exit 2
STEPS=$OUT/steps.tsv # one line per step: name, status (ok, failed, skipped), seconds, note
: >"$STEPS"
START_S=$SECONDS

say() { printf '[gpu-check] %s\n' "$*" >&2; }
record() { printf '%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "${4//$'\t'/ }" >>"$STEPS"; }

# step NAME COMMAND...: runs COMMAND with its output in $OUT/NAME.log and records the outcome.
step() {
  local name=$1 t0=$SECONDS status=ok
  shift
  say "$name ..."
  "$@" >"$OUT/$name.log" 2>&1 || status=failed
  record "$name" "$status" "$((SECONDS - t0))" "$(tail -n 1 "$OUT/$name.log")"
  say "$name: $status ($((SECONDS - t0)) s)"
  [[ $status == ok ]]
}

# finish REASON: writes the report (whatever has been recorded) and exits.
finish() {
  [[ -n ${1:-} ]] && record stopped failed 0 "$1"
  "$PYTHON" "$ROOT/scripts/gpu_check_report.py" "$OUT" "$((SECONDS - START_S))" || say "writing the report failed"
  say "report: $OUT/report.txt, $OUT/report.json"
  [[ -z ${1:-} ]]
  exit
}

# --- Kokkos and the project -----------------------------------------------------------------------
if [[ -z ${Kokkos_ROOT:-} ]]; then
  [[ -n ${KOKKOS_SOURCE_DIR:-} ]] || {
    say "set KOKKOS_SOURCE_DIR to a Kokkos source tree (or Kokkos_ROOT to a CUDA Kokkos install)"
    exit 2
  }
  step kokkos "$ROOT/scripts/setup.sh" --cuda || finish "building the CUDA Kokkos failed (kokkos.log)"
  Kokkos_ROOT=$(sed -n 's/.*use Kokkos_ROOT=\(.*\)$/\1/p' "$OUT/kokkos.log" | tail -n 1)
  [[ -n $Kokkos_ROOT ]] || Kokkos_ROOT=$(sed -n 's/.*Kokkos: cached at \([^ ]*\) .*/\1/p' "$OUT/kokkos.log" | tail -n 1)
  [[ -n $Kokkos_ROOT ]] || finish "setup.sh did not say where the CUDA Kokkos is (kokkos.log)"
fi
export Kokkos_ROOT
record kokkos_root ok 0 "$Kokkos_ROOT"
cd "$ROOT" || finish "no $ROOT"
step configure cmake --preset cuda || finish "configuring the cuda preset failed (configure.log)"
step build cmake --build --preset cuda -j "$(nproc)" || finish "building the cuda preset failed (build.log)"
grep -ciE 'warning[: #]' "$OUT/build.log" >"$OUT/build-warnings.txt"

# --- is there a device? ---------------------------------------------------------------------------
step info "$BIN/grt-kokkos" info
grep -q '^execution space: *Cuda' "$OUT/info.log" ||
  finish "no usable GPU: $(grep -m 1 '^device:' "$OUT/info.log" || tail -n 1 "$OUT/info.log")"
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader >"$OUT/gpu.txt" 2>&1

# --- tests, determinism, scenes, benchmarks -------------------------------------------------------
step tests ctest --preset cuda --timeout 300 --output-junit "$OUT/tests.xml"

# Determinism: the built-in scene settled and run to 0.01 s, twice; then from the same packing
# on the OpenMP build of build/release, if there is one.
det=$OUT/determinism
mkdir -p "$det"
short=(--set time.end_s=0.01 --set output.frame_interval_s=0.005 --force)
step determinism_run_a "$BIN/grt-kokkos" run "${short[@]}" -o "$det/cuda-a.h5" --save-packing "$det/packing.ckpt"
step determinism_run_b "$BIN/grt-kokkos" run "${short[@]}" -o "$det/cuda-b.h5"
if [[ -x $ROOT/build/release/bin/grt-kokkos ]]; then
  OMP_NUM_THREADS=$(nproc) step determinism_run_openmp "$ROOT/build/release/bin/grt-kokkos" run "${short[@]}" \
    -o "$det/openmp.h5" --packing "$det/packing.ckpt"
  step determinism_run_cuda_packed "$BIN/grt-kokkos" run "${short[@]}" -o "$det/cuda-packed.h5" \
    --packing "$det/packing.ckpt"
else
  record determinism_run_openmp skipped 0 "no OpenMP build in build/release"
fi
# The same with friction (contacts.friction = contacts.wall_friction = 0.3), twice from the packing.
friction=(--set contacts.friction=0.3 --set contacts.wall_friction=0.3 --packing "$det/packing.ckpt")
step determinism_friction_a "$BIN/grt-kokkos" run "${short[@]}" "${friction[@]}" -o "$det/cuda-friction-a.h5"
step determinism_friction_b "$BIN/grt-kokkos" run "${short[@]}" "${friction[@]}" -o "$det/cuda-friction-b.h5"

# The built-in scene (0.05 s) and the paper's cell (packing of ~1e5 grains, then 0.005 s; stopped
# after GRT_GPU_CHECK_PAPER_S): seconds per step per phase from the output's /stats.
step builtin_scene "$BIN/grt-kokkos" run --set time.end_s=0.05 --force -o "$OUT/builtin.h5"
step paper_scene timeout "$PAPER_LIMIT_S" "$BIN/grt-kokkos" run scenes/prl2007-140um.toml \
  --set time.end_s=0.005 --force -o "$OUT/paper.h5"

# Benchmarks: the whole step of the built-in scene, and the kernels at their largest sizes with a
# short minimum time (Google Benchmark 1.7: seconds without a unit).
# The simulation bench also logs its launches per step by kernel label (bench_simulation.log);
# BM_MgCgExecution says up to which grid one team beats launches for MG-CG on this GPU
# (SolverSettings::one_team_max_device_nodes).
bench() {
  local name=$1 filter=$2
  step "bench_$name" env GRT_BENCH_LAUNCH_LABELS=1 "$BIN/grt-bench-$name" "--benchmark_filter=$filter" \
    --benchmark_min_time=0.05 --benchmark_out="$OUT/bench-$name.json" --benchmark_out_format=json
}
bench simulation '.'
bench kernels 'BM_Triad/16777216|BM_DeterministicDot'
bench smoothing 'N:1000000'
bench contacts '(BM_BinGrains|BM_DetectContacts|BM_ColourContacts|BM_WarmStartImpulses)/1000000'
bench pressure 'BM_StencilApply|BM_RedBlackSweep|BM_FourColour|BM_Restrict|BM_Prolongate|BM_MgCgExecution'

finish ""
