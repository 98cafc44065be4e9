#!/usr/bin/env bash
# Installs what grt-kokkos needs on Debian 12 and provides a Kokkos with the OpenMP backend.
# Idempotent: a second run checks and returns in seconds. Run as root (or with sudo available).
#
# Environment:
#   Kokkos_ROOT        use this Kokkos install (must have OpenMP or CUDA enabled)
#   KOKKOS_SOURCE_DIR  build Kokkos from this source tree instead of Debian's trilinos package
#   GRT_KOKKOS_PREFIX  where the built Kokkos goes (default /opt/grt-kokkos/kokkos-<version>)
#   GRT_CACHE_DIR      download/build cache (default /var/cache/grt-kokkos)
set -euo pipefail

PACKAGES=(g++ cmake ninja-build git pkg-config xz-utils
  libeigen3-dev libfftw3-dev libhdf5-dev hdf5-tools
  libgtest-dev libbenchmark-dev libtomlplusplus-dev libcli11-dev
  clang-format python3-numpy python3-matplotlib python3-h5py)
KOKKOS_VERSION=3.4.1
CACHE_DIR=${GRT_CACHE_DIR:-/var/cache/grt-kokkos}
PREFIX=${GRT_KOKKOS_PREFIX:-/opt/grt-kokkos/kokkos-$KOKKOS_VERSION}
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
  local src=${KOKKOS_SOURCE_DIR:-}
  if [[ -n $src ]]; then
    [[ -f $src/CMakeLists.txt ]] || die "KOKKOS_SOURCE_DIR=$src holds no CMakeLists.txt"
  else
    src=$(fetch_kokkos_source)
  fi
  build_kokkos "$src"
  has_parallel_backend "$PREFIX" || die "built Kokkos at $PREFIX has no OpenMP backend"
  say "Kokkos: built at $PREFIX ($(kokkos_devices "$PREFIX"))"
}

prepare_cache
install_packages
provide_kokkos
say "ready (log: $LOG)"
