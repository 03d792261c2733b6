#!/usr/bin/env bash
# Install everything tlsph needs on a Debian 12 machine. Idempotent: a second run only checks.
#
#   scripts/install-deps.sh            Debian packages + Kokkos/Kokkos Kernels 3.4.1 (OpenMP+Serial)
#   scripts/install-deps.sh --cuda     also a CUDA Kokkos 3.4.1 ($TLSPH_CUDA_ARCH, default HOPPER90)
#   scripts/install-deps.sh --fuzz     also clang with libFuzzer (scripts/fuzz.sh)
#   scripts/install-deps.sh --print-prefix [--cuda]   print the Kokkos prefix and exit
#
# Kokkos is built from Debian's own `trilinos` 13.2 source package, fetched through the system's apt
# configuration (no mirror address is written anywhere), checksum-verified, and installed into a
# versioned prefix under ${TLSPH_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/tlsph}. When Kokkos_ROOT is set
# (or CMAKE_PREFIX_PATH holds a Kokkos), no Kokkos is built.
set -euo pipefail

KOKKOS_VERSION=3.4.1
TRILINOS_VERSION=13.2.0
TRILINOS_DEBIAN_VERSION=13.2.0-4
TRILINOS_TARBALL=trilinos_${TRILINOS_VERSION}.orig.tar.gz
TRILINOS_SHA256=0ddb47784ba7b8a6b9a07a4822b33be508feb4ccd54301b2a5d10c9e54524b90

CACHE=${TLSPH_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/tlsph}
JOBS=${TLSPH_JOBS:-$(nproc)}
WANT_CUDA=0
WANT_FUZZ=0
PRINT_PREFIX=0
for arg in "$@"; do
  case "$arg" in
    --cuda) WANT_CUDA=1 ;;
    --fuzz) WANT_FUZZ=1 ;;
    --print-prefix) PRINT_PREFIX=1 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "install-deps: unknown option '$arg' (try --help)" >&2; exit 2 ;;
  esac
done

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
OPENMP_PREFIX=$CACHE/kokkos-${KOKKOS_VERSION}-openmp
# One prefix per arch (kokkos-3.4.1-cuda-hopper90, ...-ampere80): a build for one arch is never
# taken for another. The arch and its default come from install-kokkos-cuda.sh.
if [ "$WANT_CUDA" = 1 ]; then
  CUDA_ARCH=$(bash "$HERE/install-kokkos-cuda.sh" --print-arch) || exit 1
  CUDA_PREFIX=$CACHE/kokkos-${KOKKOS_VERSION}-cuda-${CUDA_ARCH,,}
fi
if [ "$PRINT_PREFIX" = 1 ]; then
  if [ "$WANT_CUDA" = 1 ]; then echo "$CUDA_PREFIX"; else echo "$OPENMP_PREFIX"; fi
  exit 0
fi

say() { printf '[install-deps] %s\n' "$*"; }
die() {
  printf '[install-deps] ERROR: %s\n' "$1" >&2
  [ $# -gt 1 ] && printf '[install-deps]   try: %s\n' "$2" >&2
  exit 1
}

SUDO=""
if [ "$(id -u)" != 0 ]; then
  command -v sudo >/dev/null 2>&1 && SUDO=sudo || SUDO=""
fi

# ---------------------------------------------------------------- Debian packages
PACKAGES=(build-essential cmake ninja-build pkg-config dpkg-dev
  libhdf5-dev hdf5-tools libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev  libopenmpi-dev openmpi-bin libhdf5-openmpi-dev
  python3 python3-h5py python3-matplotlib python3-numpy)
[ "$WANT_FUZZ" = 1 ] && PACKAGES+=(clang libclang-rt-14-dev)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  [ "$(id -u)" = 0 ] || [ -n "$SUDO" ] || die "need root (or sudo) to install: ${missing[*]}" \
    "run as root, or install them yourself: apt-get install ${missing[*]}"
  say "installing Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q >/dev/null || die "apt-get update failed" "check the network and /etc/apt/sources.list.d"
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null \
    || die "apt-get install failed for: ${missing[*]}" "run 'apt-get install ${missing[*]}' by hand to see why"
else
  say "Debian packages: all present"
fi

# ---------------------------------------------------------------- Kokkos
user_kokkos() {
  [ -n "${Kokkos_ROOT:-}" ] && return 0
  local d
  IFS=':;' read -r -a dirs <<<"${CMAKE_PREFIX_PATH:-}"
  for d in "${dirs[@]}"; do
    [ -n "$d" ] && ls "$d"/lib*/cmake/Kokkos/KokkosConfig.cmake >/dev/null 2>&1 && return 0
  done
  return 1
}
if user_kokkos; then
  say "using your Kokkos (Kokkos_ROOT='${Kokkos_ROOT:-}', CMAKE_PREFIX_PATH='${CMAKE_PREFIX_PATH:-}'): building none"
  exit 0
fi

mkdir -p "$CACHE"
SRC=$CACHE/src
fetch_trilinos() {
  local tarball=$SRC/$TRILINOS_TARBALL
  if [ -f "$tarball" ] && echo "$TRILINOS_SHA256  $tarball" | sha256sum -c --status; then
    return 0
  fi
  mkdir -p "$SRC"
  say "fetching Debian source package trilinos=$TRILINOS_DEBIAN_VERSION (about 166 MB, once)"
  # A private deb-src list derived from the system's own apt sources: same URIs, Types: deb-src.
  local apt=$CACHE/apt
  rm -rf "$apt" && mkdir -p "$apt/lists/partial" "$apt/sources.list.d"
  local found=0 f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    sed -e 's/^Types:.*/Types: deb-src/' "$f" >"$apt/sources.list.d/$(basename "$f")"
    found=1
  done
  if [ -f /etc/apt/sources.list ]; then
    grep -E '^deb ' /etc/apt/sources.list | sed -e 's/^deb /deb-src /' >"$apt/sources.list" || true
    [ -s "$apt/sources.list" ] && found=1
  fi
  touch "$apt/sources.list"
  [ $found = 1 ] || die "no apt sources found in /etc/apt" "configure apt for Debian bookworm first"
  local opts=(-o "Dir::Etc::SourceList=$apt/sources.list" -o "Dir::Etc::SourceParts=$apt/sources.list.d"
    -o "Dir::State::Lists=$apt/lists" -o "Dir::Cache::archives=$apt")
  apt-get "${opts[@]}" update -q >/dev/null 2>"$apt/update.log" \
    || die "apt-get update of the deb-src list failed (see $apt/update.log)" "check the network"
  (cd "$SRC" && apt-get "${opts[@]}" source --download-only -q "trilinos=$TRILINOS_DEBIAN_VERSION" >"$apt/source.log" 2>&1) \
    || die "apt-get source trilinos=$TRILINOS_DEBIAN_VERSION failed (see $apt/source.log)" \
      "the bookworm source archive must be reachable through your apt sources"
  echo "$TRILINOS_SHA256  $tarball" | sha256sum -c --status \
    || die "checksum mismatch for $tarball" "delete it and run again"
  rm -f "$SRC"/trilinos_*.debian.tar.* "$SRC"/trilinos_*.dsc
  say "checksum ok: $TRILINOS_SHA256"
}

extract_kokkos() {
  local tree=$SRC/trilinos-$TRILINOS_VERSION
  [ -f "$tree/packages/kokkos/CMakeLists.txt" ] && [ -f "$tree/packages/kokkos-kernels/CMakeLists.txt" ] && return 0
  say "extracting packages/kokkos and packages/kokkos-kernels"
  mkdir -p "$tree"
  tar -xzf "$SRC/$TRILINOS_TARBALL" -C "$tree" --strip-components=1 --wildcards \
    '*/packages/kokkos/*' '*/packages/kokkos-kernels/*' \
    || die "could not extract Kokkos from $SRC/$TRILINOS_TARBALL" "delete $SRC and run again"
}

build_kokkos() { # prefix, extra cmake args...
  local prefix=$1; shift
  local tree=$SRC/trilinos-$TRILINOS_VERSION
  local b=$CACHE/build/$(basename "$prefix")
  rm -rf "$b" && mkdir -p "$b"
  say "building Kokkos $KOKKOS_VERSION into $prefix"
  local t0=$SECONDS
  cmake -S "$tree/packages/kokkos" -B "$b/kokkos" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_CXX_STANDARD=17 -DCMAKE_POSITION_INDEPENDENT_CODE=ON \
    -DKokkos_ENABLE_SERIAL=ON -DKokkos_ENABLE_TESTS=OFF -DKokkos_ENABLE_EXAMPLES=OFF "$@" \
    >"$b/kokkos-configure.log" 2>&1 || die "Kokkos configure failed (see $b/kokkos-configure.log)"
  cmake --build "$b/kokkos" -j "$JOBS" >"$b/kokkos-build.log" 2>&1 \
    || die "Kokkos build failed (see $b/kokkos-build.log)"
  cmake --install "$b/kokkos" >/dev/null || die "Kokkos install failed"
  say "Kokkos built in $((SECONDS - t0)) s; building Kokkos Kernels $KOKKOS_VERSION"
  t0=$SECONDS
  # Explicit instantiation for double / int ordinal / int offset only: what tlsph uses.
  cmake -S "$tree/packages/kokkos-kernels" -B "$b/kk" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$prefix" -DKokkos_ROOT="$prefix" -DCMAKE_POSITION_INDEPENDENT_CODE=ON \
    -DKokkosKernels_ADD_DEFAULT_ETI=OFF -DKokkosKernels_INST_DOUBLE=ON \
    -DKokkosKernels_INST_ORDINAL_INT=ON -DKokkosKernels_INST_OFFSET_INT=ON \
    -DKokkosKernels_INST_OFFSET_SIZE_T=OFF -DKokkosKernels_INST_LAYOUTLEFT=ON \
    -DKokkosKernels_ENABLE_TESTS=OFF ${KK_EXTRA:-} \
    >"$b/kk-configure.log" 2>&1 || die "Kokkos Kernels configure failed (see $b/kk-configure.log)"
  cmake --build "$b/kk" -j "$JOBS" >"$b/kk-build.log" 2>&1 \
    || die "Kokkos Kernels build failed (see $b/kk-build.log)"
  cmake --install "$b/kk" >/dev/null || die "Kokkos Kernels install failed"
  say "Kokkos Kernels built in $((SECONDS - t0)) s"
  rm -rf "$b"
  echo "kokkos $KOKKOS_VERSION from trilinos $TRILINOS_DEBIAN_VERSION sha256 $TRILINOS_SHA256" >"$prefix/.tlsph-complete"
}

if [ -f "$OPENMP_PREFIX/.tlsph-complete" ]; then
  say "Kokkos $KOKKOS_VERSION (OpenMP+Serial): cached at $OPENMP_PREFIX"
else
  fetch_trilinos
  extract_kokkos
  rm -rf "$OPENMP_PREFIX"
  build_kokkos "$OPENMP_PREFIX" -DKokkos_ENABLE_OPENMP=ON
fi

if [ "$WANT_CUDA" = 1 ]; then
  # The sources are needed even when the OpenMP prefix above came from the cache.
  if [ ! -f "$CUDA_PREFIX/.tlsph-complete" ]; then
    fetch_trilinos
    extract_kokkos
  fi
  bash "$HERE/install-kokkos-cuda.sh" "$CACHE" "$SRC/trilinos-$TRILINOS_VERSION" "$CUDA_PREFIX" || exit 1
fi
say "done"
