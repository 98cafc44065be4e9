#!/usr/bin/env bash
# Installs what grt-kokkos needs on Debian 12 and provides a Kokkos with the OpenMP backend.
# Idempotent: a second run checks and returns in seconds. Run as root (or with sudo available).
#
# Usage: scripts/setup.sh [--cuda] [--paraview] [--fuzz]
#   (no option)  Kokkos 3.4.1 with OpenMP + Serial, built from Debian's trilinos source package
#                (or from KOKKOS_SOURCE_DIR) into GRT_KOKKOS_PREFIX or /opt/grt-kokkos/kokkos-3.4.1
#   --cuda       Kokkos with CUDA + Serial, built from KOKKOS_SOURCE_DIR (required) with the CUDA
#                toolkit's nvcc (PATH or /usr/local/cuda) into GRT_KOKKOS_PREFIX or
#                /opt/grt-kokkos/kokkos-<version>-cuda, <version> as in the source's CMakeLists.txt
#                (4.6.01 for the 4.6.01 tag). The build uses a copy of the source under
#                GRT_CACHE_DIR (the user's tree is never edited); for CUDA >= 13 and Kokkos < 4.7 it
#                patches that copy for CUDA 13's runtime API (cudaGraphAddDependencies edge data,
#                cudaMemPrefetchAsync/cudaMemAdvise taking a cudaMemLocation; cf. kokkos PR #8298)
#                and fails if an expected spot is not found. The copy's nvcc_wrapper (installed
#                with Kokkos) defaults to the chosen architecture. Use the result with
#                Kokkos_ROOT=<prefix> or GRT_KOKKOS_PREFIX=<prefix> when configuring grt-kokkos.
#   --paraview   also install ParaView and its Python (Debian's paraview, python3-paraview; about
#                830 MB here), for pvpython and the test paraview_readers, which is skipped without it
#   --fuzz       also install clang 14 with its sanitizer and libFuzzer runtimes (clang-14,
#                libclang-rt-14-dev, libfuzzer-14-dev), for the fuzz preset (docs/fuzzing.md)
#
# Environment:
#   Kokkos_ROOT        use this Kokkos install (must have OpenMP or CUDA enabled; not with --cuda)
#   KOKKOS_SOURCE_DIR  build Kokkos from this source tree instead of Debian's trilinos package;
#                      a second run skips the build if the same source, unchanged, is installed
#                      at the prefix with the same options (delete the prefix to force a rebuild)
#   GRT_KOKKOS_PREFIX  where the built Kokkos goes (defaults above)
#   GRT_KOKKOS_ARCH    --cuda only: Kokkos GPU architecture (HOPPER90, AMPERE80, ADA89, ...);
#                      default: the first GPU's compute capability from nvidia-smi, else HOPPER90
#   GRT_CACHE_DIR      download/build cache (default /var/cache/grt-kokkos)
set -euo pipefail

CUDA_MODE=0
PARAVIEW=0
FUZZ=0
for arg in "$@"; do
  case $arg in
    --cuda) CUDA_MODE=1 ;;
    --paraview) PARAVIEW=1 ;;
    --fuzz) FUZZ=1 ;;
    -h | --help)
      sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"
      exit 0
      ;;
    *)
      printf '[setup] error: unknown option %s (try --help)\n' "$arg" >&2
      exit 2
      ;;
  esac
done
if ((CUDA_MODE)) && [[ -z ${KOKKOS_SOURCE_DIR:-} ]]; then
  printf '[setup] error: --cuda needs KOKKOS_SOURCE_DIR, a Kokkos source tree (e.g. the 4.6.01 release)\n' >&2
  exit 2
fi

PACKAGES=(g++ cmake ninja-build git pkg-config xz-utils
  libeigen3-dev libfftw3-dev libhdf5-dev hdf5-tools
  libgtest-dev libbenchmark-dev libtomlplusplus-dev libcli11-dev libopenmpi-dev openmpi-bin
  clang-format python3-numpy python3-matplotlib python3-h5py python3-pil ffmpeg)
((PARAVIEW)) && PACKAGES+=(paraview python3-paraview)
# libclang-rt-14-dev holds the ASan, UBSan and libFuzzer runtimes; clang-14 only recommends it.
((FUZZ)) && PACKAGES+=(clang-14 libclang-rt-14-dev libfuzzer-14-dev)
KOKKOS_VERSION=3.4.1
CACHE_DIR=${GRT_CACHE_DIR:-/var/cache/grt-kokkos}
PREFIX=${GRT_KOKKOS_PREFIX:-/opt/grt-kokkos/kokkos-$KOKKOS_VERSION} # --cuda: set in provide_cuda_kokkos
LOG=${CACHE_DIR}/setup.log

say() { printf '[setup] %s\n' "$*" >&2; }
die() {
  {
    printf '[setup] error: %s\n' "$*"
    [[ -s $LOG ]] && printf '[setup] last lines of %s:\n' "$LOG" && tail -n 15 "$LOG" | sed 's/^/    /'
  } >&2
  exit 1
}

as_root() {
  if [[ $(id -u) -eq 0 ]]; then "$@"
  elif command -v sudo >/dev/null; then sudo "$@"
  else die "need root for: $* (run this script as root)"; fi
}

# Runs a command with its output in the log; the log's tail is shown if it fails.
logged() { "$@" >>"$LOG" 2>&1; }

prepare_cache() {
  as_root mkdir -p "$CACHE_DIR" "$(dirname "$PREFIX")"
  as_root chown "$(id -u):$(id -g)" "$CACHE_DIR" 2>/dev/null || true
  : >"$LOG"
}

install_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]} == 0)); then
    say "Debian packages: all ${#PACKAGES[@]} present"
    return
  fi
  say "installing ${#missing[@]} Debian packages: ${missing[*]}"
  logged as_root apt-get update || die "apt-get update failed"
  DEBIAN_FRONTEND=noninteractive logged as_root apt-get install -y --no-install-recommends "${missing[@]}" ||
    die "apt-get install failed for: ${missing[*]}"
}

# Prints the device list of the Kokkos install at $1 (e.g. "OPENMP;SERIAL"), empty if none.
kokkos_devices() {
  local cfg
  cfg=$(find "$1" -name KokkosConfigCommon.cmake 2>/dev/null | head -n 1)
  [[ -n $cfg ]] && sed -n 's/^set(Kokkos_DEVICES "\{0,1\}\([^")]*\)"\{0,1\})/\1/Ip' "$cfg"
}

has_parallel_backend() { kokkos_devices "$1" | grep -Eq 'OPENMP|CUDA'; }

enable_deb_src() {
  local src=/etc/apt/sources.list.d/debian.sources dst=/etc/apt/sources.list.d/grt-kokkos-deb-src.sources
  [[ -f $dst ]] && return
  [[ -f $src ]] || die "no $src to derive deb-src entries from; set KOKKOS_SOURCE_DIR to a Kokkos checkout"
  say "enabling deb-src entries (copied from $src)"
  sed 's/^Types: deb$/Types: deb-src/' "$src" | as_root tee "$dst" >/dev/null
  logged as_root apt-get update || die "apt-get update (deb-src) failed"
}

# Extracts Kokkos from Debian's trilinos source package into $CACHE_DIR and prints its path.
fetch_kokkos_source() {
  local dir=$CACHE_DIR/trilinos-src
  local existing
  existing=$(find "$dir" -maxdepth 3 -path '*/packages/kokkos' -type d 2>/dev/null | head -n 1)
  if [[ -n $existing && -f $existing/CMakeLists.txt ]]; then
    echo "$existing"
    return
  fi
  enable_deb_src
  mkdir -p "$dir"
  say "downloading Debian's trilinos source package (~166 MB, once)"
  (cd "$dir" && logged apt-get source --download-only trilinos) || die "apt-get source trilinos failed"
  local tarball
  tarball=$(ls "$dir"/trilinos_*.orig.tar.* 2>/dev/null | head -n 1)
  [[ -n $tarball ]] || die "no trilinos orig tarball in $dir"
  say "extracting packages/kokkos from $(basename "$tarball")"
  (cd "$dir" && logged tar -xf "$tarball" --wildcards '*/packages/kokkos/*') || die "extracting kokkos failed"
  find "$dir" -maxdepth 3 -path '*/packages/kokkos' -type d | head -n 1
}

build_kokkos() {
  local src=$1 build=$CACHE_DIR/kokkos-build
  say "building Kokkos from $src (OpenMP + Serial) into $PREFIX"
  rm -rf "$build"
  logged cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$PREFIX" -DCMAKE_CXX_STANDARD=17 -DBUILD_SHARED_LIBS=ON \
    -DKokkos_ENABLE_OPENMP=ON -DKokkos_ENABLE_SERIAL=ON || die "configuring Kokkos failed"
  logged cmake --build "$build" || die "building Kokkos failed"
  logged as_root cmake --install "$build" || die "installing Kokkos failed"
  rm -rf "$build"
}

# --- source builds: version, stamp ---------------------------------------------------------------

# Prints the Kokkos version of the source tree at $1 as its release tags spell it: 4.6.01 for
# Kokkos >= 4 (two-digit patch), 3.4.1 before.
kokkos_source_version() {
  local v major minor patch
  v=$(sed -n 's/^ *set *( *Kokkos_VERSION_\(MAJOR\|MINOR\|PATCH\) \{1,\}\([0-9]\{1,\}\) *)/\2/Ip' \
    "$1/CMakeLists.txt" | head -n 3 | tr '\n' ' ')
  read -r major minor patch <<<"$v"
  [[ -n ${patch:-} ]] || die "no Kokkos_VERSION_MAJOR/MINOR/PATCH in $1/CMakeLists.txt"
  if ((10#$major >= 4)); then
    printf '%d.%d.%02d\n' "$((10#$major))" "$((10#$minor))" "$((10#$patch))"
  else
    printf '%d.%d.%d\n' "$((10#$major))" "$((10#$minor))" "$((10#$patch))"
  fi
}

# True if version $1 >= version $2 (dotted numbers, 4.6.01 == 4.6.1).
version_ge() { [[ $(printf '%s\n%s\n' "$2" "$1" | sort -V | head -n 1) == "$2" ]]; }

STAMP_NAME=.grt-kokkos-build

# The stamp a build from source $1 with settings $2 leaves in $PREFIX.
build_stamp() { printf 'source=%s\n%s\n' "$(cd "$1" && pwd -P)" "$2"; }

# True if $PREFIX holds a build of source $1 with settings $2 and no file of $1 changed since.
build_is_current() {
  local stamp=$PREFIX/$STAMP_NAME
  [[ -f $stamp && $(cat "$stamp") == "$(build_stamp "$1" "$2")" ]] || return 1
  [[ -z $(find "$1" -newer "$stamp" -type f -print -quit 2>/dev/null) ]]
}

write_stamp() { build_stamp "$1" "$2" | as_root tee "$PREFIX/$STAMP_NAME" >/dev/null; }

# --- CUDA build (--cuda) ---------------------------------------------------------------------------

# Prints the path of nvcc (PATH, else /usr/local/cuda/bin) and puts its folder on PATH, where
# nvcc_wrapper looks for it.
find_nvcc() {
  local nvcc
  nvcc=$(command -v nvcc 2>/dev/null || true)
  [[ -n $nvcc ]] || for nvcc in /usr/local/cuda/bin/nvcc /usr/local/cuda-*/bin/nvcc ""; do
    [[ -x $nvcc ]] && break
  done
  [[ -n $nvcc && -x $nvcc ]] || die "--cuda: no nvcc on PATH or in /usr/local/cuda*/bin (install the CUDA toolkit)"
  echo "$nvcc"
}

# Prints the CUDA release of nvcc $1, e.g. 13.0.
cuda_version() {
  "$1" --version | sed -n 's/.*release \([0-9]\{1,\}\.[0-9]\{1,\}\).*/\1/p' | head -n 1
}

# Prints "<Kokkos arch> <sm_XX>" for the build: GRT_KOKKOS_ARCH, else the first GPU's compute
# capability, else HOPPER90. Names are checked against the source's cmake/kokkos_arch.cmake.
cuda_arch() {
  local table=$1/cmake/kokkos_arch.cmake arch=${GRT_KOKKOS_ARCH:-} cap sm line
  [[ -f $table ]] || die "no $table to check the CUDA architecture against"
  if [[ -n $arch ]]; then
    arch=${arch#Kokkos_ARCH_}
    arch=${arch^^}
    line=$(grep -E "^check_cuda_arch\($arch sm_[0-9]+\)" "$table" | head -n 1) ||
      die "GRT_KOKKOS_ARCH=$GRT_KOKKOS_ARCH is not a CUDA architecture of this Kokkos; it knows: $(
        sed -n 's/^check_cuda_arch(\([A-Z0-9]*\) .*/\1/p' "$table" | tr '\n' ' ')"
    say "CUDA architecture $arch (GRT_KOKKOS_ARCH)"
  else
    cap=$(nvidia-smi --query-gpu=compute_cap --format=csv,noheader 2>/dev/null | head -n 1 | tr -d ' \r' || true)
    if [[ $cap =~ ^[0-9]+\.[0-9]$ ]]; then
      sm=sm_${cap/./}
      line=$(grep -E "^check_cuda_arch\([A-Z0-9]+ $sm\)" "$table" | head -n 1) ||
        die "the GPU's compute capability $cap ($sm) is unknown to this Kokkos; set GRT_KOKKOS_ARCH"
      say "CUDA architecture $(sed 's/^check_cuda_arch(\([A-Z0-9]*\) .*/\1/' <<<"$line") (GPU compute capability $cap, nvidia-smi)"
    else
      line=$(grep -E '^check_cuda_arch\(HOPPER90 sm_90\)' "$table" | head -n 1) ||
        die "this Kokkos has no HOPPER90; set GRT_KOKKOS_ARCH"
      say "CUDA architecture HOPPER90: no GPU found by nvidia-smi and GRT_KOKKOS_ARCH unset (default)"
    fi
  fi
  sed 's/^check_cuda_arch(\([A-Z0-9]*\) \(sm_[0-9]*\)).*/\1 \2/' <<<"$line"
}

# In file $1, replaces the exact text $3 (which must occur exactly once) by $4; $2 names the spot.
replace_once() {
  local file=$1 what=$2
  [[ -f $file ]] || die "patch '$what': no file $file"
  BEFORE=$3 AFTER=$4 perl -0777 -i -pe \
    '$n = s/\Q$ENV{BEFORE}\E/$ENV{AFTER}/g; END { exit(($n // 0) == 1 ? 0 : 3) }' "$file" ||
    die "patch '$what': the expected text occurs $(BEFORE=$3 perl -0777 -ne 'print scalar(() = /\Q$ENV{BEFORE}\E/g)' "$file") times in $file, not once (a Kokkos version this script does not know?)"
  say "  patched $what (${file#"$PATCH_ROOT"/})"
}

# Fails unless the tree $1 calls function $2 exactly $3 times (comment lines aside), so a Kokkos
# with a call site this script does not patch stops the build.
expect_calls() {
  local n
  n=$(grep -rnE --include='*.hpp' --include='*.cpp' --include='*.h' --include='*.cu' \
    "\\b$2[[:space:]]*\\(" "$1" | grep -cvE '^[^:]*:[0-9]+:[[:space:]]*//' || true)
  ((n == $3)) || die "CUDA 13 patch: expected $3 call(s) of $2 in $1, found $n"
}

# Adapts the Kokkos tree $1 (< 4.7) to CUDA 13's runtime API; the old calls stay under
# CUDART_VERSION < 13000.
patch_for_cuda13() {
  local src=$1 inst=$1/core/src/Cuda/Kokkos_Cuda_Instance.hpp space=$1/core/src/Cuda/Kokkos_CudaSpace.cpp
  PATCH_ROOT=$src
  expect_calls "$src" cudaGraphAddDependencies 1
  expect_calls "$src" cudaMemPrefetchAsync 1
  expect_calls "$src" cudaMemAdvise 2
  expect_calls "$src" cudaMemAdvise_v2 1
  say "patching the Kokkos copy for the CUDA 13 runtime API"

  replace_once "$inst" "cudaGraphAddDependencies: edge data argument" \
    '    return cudaGraphAddDependencies(graph, from, to, numDependencies);
' '#if CUDART_VERSION >= 13000
    return cudaGraphAddDependencies(graph, from, to, nullptr, numDependencies);
#else
    return cudaGraphAddDependencies(graph, from, to, numDependencies);
#endif
'
  replace_once "$inst" "cudaMemAdvise: cudaMemLocation" \
    '    return cudaMemAdvise(devPtr, count, advice, device);
' '#if CUDART_VERSION >= 13000
    cudaMemLocation loc;
    loc.type = device == cudaCpuDeviceId ? cudaMemLocationTypeHost
                                         : cudaMemLocationTypeDevice;
    loc.id   = device;
    return cudaMemAdvise(devPtr, count, advice, loc);
#else
    return cudaMemAdvise(devPtr, count, advice, device);
#endif
'
  replace_once "$inst" "cudaMemPrefetchAsync: cudaMemLocation and flags" \
    '    return cudaMemPrefetchAsync(devPtr, count, dstDevice,
                                get_input_stream(stream));
' '#if CUDART_VERSION >= 13000
    cudaMemLocation loc;
    loc.type = dstDevice == cudaCpuDeviceId ? cudaMemLocationTypeHost
                                            : cudaMemLocationTypeDevice;
    loc.id   = dstDevice;
    return cudaMemPrefetchAsync(devPtr, count, loc, 0,
                                get_input_stream(stream));
#else
    return cudaMemPrefetchAsync(devPtr, count, dstDevice,
                                get_input_stream(stream));
#endif
'
  # Only with KOKKOS_IMPL_DEBUG_CUDA_PIN_UVM_TO_HOST defined.
  replace_once "$space" "cudaMemAdvise (UVM pinned to host): cudaMemLocation" \
    '    if (Kokkos::CudaUVMSpace::cuda_pin_uvm_to_host())
      KOKKOS_IMPL_CUDA_SAFE_CALL(
          cudaMemAdvise(ptr, arg_alloc_size, cudaMemAdviseSetPreferredLocation,
                        cudaCpuDeviceId));
' '    if (Kokkos::CudaUVMSpace::cuda_pin_uvm_to_host()) {
#if CUDART_VERSION >= 13000
      cudaMemLocation loc;
      loc.type = cudaMemLocationTypeHost;
      loc.id   = cudaCpuDeviceId;
      KOKKOS_IMPL_CUDA_SAFE_CALL(cudaMemAdvise(
          ptr, arg_alloc_size, cudaMemAdviseSetPreferredLocation, loc));
#else
      KOKKOS_IMPL_CUDA_SAFE_CALL(
          cudaMemAdvise(ptr, arg_alloc_size, cudaMemAdviseSetPreferredLocation,
                        cudaCpuDeviceId));
#endif
    }
'
  # Only with Kokkos_ENABLE_IMPL_CUDA_UNIFIED_MEMORY: CUDA 13 drops cudaMemAdvise_v2, whose
  # signature cudaMemAdvise now has.
  replace_once "$space" "cudaMemAdvise_v2 (unified memory): cudaMemAdvise" \
    '      KOKKOS_IMPL_CUDA_SAFE_CALL(cudaMemAdvise_v2(
          ptr, arg_alloc_size, cudaMemAdviseSetPreferredLocation, loc));
' '#if CUDART_VERSION >= 13000
      KOKKOS_IMPL_CUDA_SAFE_CALL(cudaMemAdvise(
          ptr, arg_alloc_size, cudaMemAdviseSetPreferredLocation, loc));
#else
      KOKKOS_IMPL_CUDA_SAFE_CALL(cudaMemAdvise_v2(
          ptr, arg_alloc_size, cudaMemAdviseSetPreferredLocation, loc));
#endif
'
}

# Makes the nvcc_wrapper of tree $1 default to architecture $2 (4.6's sm_70 is gone in CUDA 13;
# CMake's compiler checks call the wrapper without -arch).
set_wrapper_arch() {
  local wrapper=$1/bin/nvcc_wrapper
  grep -qE '^default_arch="sm_[0-9]+"$' "$wrapper" 2>/dev/null ||
    die "no 'default_arch=\"sm_NN\"' line in $wrapper"
  sed -i -E "s/^default_arch=\"sm_[0-9]+\"\$/default_arch=\"$2\"/" "$wrapper"
  say "  nvcc_wrapper: default architecture $2"
}

provide_cuda_kokkos() {
  [[ -z ${Kokkos_ROOT:-} ]] || die "--cuda builds a Kokkos; unset Kokkos_ROOT (=$Kokkos_ROOT) or drop --cuda"
  local src=${KOKKOS_SOURCE_DIR:-}
  [[ -n $src ]] || die "--cuda needs KOKKOS_SOURCE_DIR, a Kokkos source tree (e.g. the 4.6.01 release)"
  [[ -f $src/CMakeLists.txt ]] || die "KOKKOS_SOURCE_DIR=$src holds no CMakeLists.txt"
  local version nvcc cuda arch sm patch=no
  version=$(kokkos_source_version "$src")
  PREFIX=${GRT_KOKKOS_PREFIX:-/opt/grt-kokkos/kokkos-$version-cuda}
  nvcc=$(find_nvcc)
  PATH=$(dirname "$nvcc"):$PATH
  cuda=$(cuda_version "$nvcc")
  [[ -n $cuda ]] || die "cannot read the CUDA release from '$nvcc --version'"
  arch=$(cuda_arch "$src")
  read -r arch sm <<<"$arch"
  version_ge "$cuda" 13.0 && ! version_ge "$version" 4.7 && patch=cuda13
  local settings="version=$version
backend=CUDA;SERIAL
arch=$arch
cuda=$cuda ($nvcc)
patch=$patch"
  if build_is_current "$src" "$settings" && kokkos_devices "$PREFIX" | grep -q CUDA; then
    say "Kokkos: cached at $PREFIX ($(kokkos_devices "$PREFIX"), $arch, CUDA $cuda)"
    return
  fi

  local copy=$CACHE_DIR/kokkos-$version-cuda-src build=$CACHE_DIR/kokkos-$version-cuda-build
  say "copying $src to $copy"
  rm -rf "$copy" "$build"
  mkdir -p "$copy"
  (cd "$src" && tar -cf - --exclude=.git .) | tar -xf - -C "$copy" || die "copying $src failed"
  if [[ $patch == cuda13 ]]; then
    patch_for_cuda13 "$copy"
  elif version_ge "$version" 4.7; then
    say "Kokkos $version: no CUDA 13 patches needed"
  else
    say "CUDA $cuda < 13: no CUDA 13 patches needed"
  fi
  set_wrapper_arch "$copy" "$sm"

  local lambda=()
  version_ge "$version" 4.0 || lambda=(-DKokkos_ENABLE_CUDA_LAMBDA=ON) # always on (deprecated) since 4.0
  say "building Kokkos $version from $copy (CUDA $cuda + Serial, $arch) into $PREFIX"
  rm -f "$PREFIX/$STAMP_NAME"
  # Kokkos records the compiler it was built with (for its users' builds): use the wrapper at the
  # place the install puts it, not the copy in the cache.
  as_root install -D -m 755 "$copy/bin/nvcc_wrapper" "$PREFIX/bin/nvcc_wrapper" ||
    die "cannot write $PREFIX/bin/nvcc_wrapper"
  logged cmake -S "$copy" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$PREFIX" -DCMAKE_CXX_COMPILER="$PREFIX/bin/nvcc_wrapper" \
    -DCMAKE_CXX_STANDARD=17 -DCMAKE_CXX_EXTENSIONS=OFF -DBUILD_SHARED_LIBS=ON \
    -DKokkos_ENABLE_CUDA=ON -DKokkos_ENABLE_SERIAL=ON "-DKokkos_ARCH_$arch=ON" "${lambda[@]}" ||
    die "configuring Kokkos (CUDA) failed"
  logged cmake --build "$build" || die "building Kokkos (CUDA) failed"
  logged as_root cmake --install "$build" || die "installing Kokkos (CUDA) failed"
  rm -rf "$build"
  kokkos_devices "$PREFIX" | grep -q CUDA || die "built Kokkos at $PREFIX has no CUDA backend"
  write_stamp "$src" "$settings"
  say "Kokkos: built at $PREFIX ($(kokkos_devices "$PREFIX"), $arch, CUDA $cuda); use Kokkos_ROOT=$PREFIX"
}

provide_kokkos() {
  if [[ -n ${Kokkos_ROOT:-} ]]; then
    has_parallel_backend "$Kokkos_ROOT" ||
      die "Kokkos_ROOT=$Kokkos_ROOT has no OpenMP or CUDA backend (devices: '$(kokkos_devices "$Kokkos_ROOT")')"
    say "Kokkos: using Kokkos_ROOT=$Kokkos_ROOT ($(kokkos_devices "$Kokkos_ROOT"))"
    return
  fi
  if [[ -z ${KOKKOS_SOURCE_DIR:-} ]] && has_parallel_backend "$PREFIX"; then
    say "Kokkos: cached at $PREFIX ($(kokkos_devices "$PREFIX"))"
    return
  fi
  local src=${KOKKOS_SOURCE_DIR:-} settings=""
  if [[ -n $src ]]; then
    [[ -f $src/CMakeLists.txt ]] || die "KOKKOS_SOURCE_DIR=$src holds no CMakeLists.txt"
    settings="version=$(kokkos_source_version "$src")
backend=OPENMP;SERIAL"
    if build_is_current "$src" "$settings" && has_parallel_backend "$PREFIX"; then
      say "Kokkos: cached at $PREFIX ($(kokkos_devices "$PREFIX"), built from $src)"
      return
    fi
  else
    src=$(fetch_kokkos_source)
  fi
  build_kokkos "$src"
  has_parallel_backend "$PREFIX" || die "built Kokkos at $PREFIX has no OpenMP backend"
  [[ -z $settings ]] || write_stamp "$src" "$settings"
  say "Kokkos: built at $PREFIX ($(kokkos_devices "$PREFIX"))"
}

prepare_cache
install_packages
if ((CUDA_MODE)); then
  provide_cuda_kokkos
else
  provide_kokkos
fi
say "ready (log: $LOG)"
