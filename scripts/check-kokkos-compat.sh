#!/usr/bin/env bash
# Compile-only check of every tlsph source against newer Kokkos headers than the 3.4.1 we build on.
#
#   scripts/check-kokkos-compat.sh [--only 4|5] [--jobs N] [--keep] [--verbose]
#
# Checks (g++ -fsyntax-only, nothing is linked or run):
#   (a) Kokkos 4.5.1 + Kokkos Kernels 4.5.1, -std=c++17, headers of Debian's libtrilinos-kokkos-dev and
#       libtrilinos-kokkos-kernels-dev 16.1 (Kokkos configured Serial-only);
#   (b) Kokkos 5.2.2, -std=c++20 -fopenmp, headers of Debian's libkokkos-dev 5.2.2 (configured OpenMP-only).
#       There is no Kokkos Kernels 5.x package: Kokkos Kernels comes from the KK 4.5.1 headers, adapted
#       (stride_N() -> stride(N), ETI for OpenMP instead of Serial, Kokkos 4.5.1's StaticCrsGraph; see
#       KK5 below); when the first error lies inside those KK headers (a part of KK 4.5.1 that still does
#       not compile on Kokkos 5) the file is reported SKIP with a note, not as a failure (its own use of
#       KK is still checked in (a)).
# Files: src/*.cpp, src/*.cpp.in (placeholders replaced by dummies), src/app/*.cpp, perf/*.cpp,
#   tests/host_*.cpp, every tests/tst*.hpp wrapped as a translation unit by tests/BackendTest.cpp.in,
#   and every include/tlsph/**/*.hpp included alone (header self-containment). The test headers are
#   instantiated for the one backend each header set enables: Serial on 4.5.1, OpenMP on 5.2.2.
# The .deb packages are fetched once with `apt-get download` through a private apt list derived from the
# system's /etc/apt sources (same URIs, newer suites), unpacked with dpkg-deb -x into
#   ${TLSPH_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/tlsph}/compat/
# and reused after that. Exit status: 0 all passed, 1 a file failed, 2 usage, 77 headers not obtainable.
# Environment: TLSPH_COMPAT_JOBS (default 2), TLSPH_COMPAT_CXX (default g++), TLSPH_COMPAT_CXXFLAGS (extra).
set -euo pipefail

TOP=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
CACHE=${TLSPH_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/tlsph}/compat
JOBS=${TLSPH_COMPAT_JOBS:-2}
CXX=${TLSPH_COMPAT_CXX:-g++}
ONLY=""
KEEP=0
VERBOSE=0
while [ $# -gt 0 ]; do
  case "$1" in
    --only) ONLY=${2:-}; shift ;;
    --only=*) ONLY=${1#--only=} ;;
    --jobs|-j) JOBS=${2:-}; shift ;;
    --keep) KEEP=1 ;;
    --verbose|-v) VERBOSE=1 ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "check-kokkos-compat: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
  shift
done
case "$ONLY" in "" | 4 | 5) ;; *) echo "check-kokkos-compat: --only takes 4 or 5" >&2; exit 2 ;; esac

say() { printf '[compat] %s\n' "$*"; }
unavailable() {
  printf '[compat] ERROR: %s\n' "$1" >&2
  [ $# -gt 1 ] && printf '[compat]   %s\n' "$2" >&2
  exit 77
}
T0=$(date +%s.%N)

# ---------------------------------------------------------------- packages (pinned by version prefix)
# name|version glob|what it must contain
PKGS=(
  "libtrilinos-kokkos-dev|16.1.*|usr/include/kokkos/Kokkos_Core.hpp"
  "libtrilinos-kokkos-kernels-dev|16.1.*|usr/include/trilinos/KokkosKernels_config.h"
  "libkokkos-dev|5.2.2-*|usr/include/kokkos/Kokkos_Core.hpp"
)
# Suites searched, newest first. Checked here: only sid carries Trilinos 16.1 and Kokkos 5.2.2 (trixie has
# Trilinos 13.2, forky neither); forky is listed so that the packages are still found once they migrate.
SUITES="sid forky"
ROOT4=$CACHE/kokkos-4.5.1 # libtrilinos-kokkos-dev + libtrilinos-kokkos-kernels-dev
ROOT5=$CACHE/kokkos-5.2.2 # libkokkos-dev

make_apt_list() { # $1: private apt dir. Same URIs and keys as the system's sources, other suites.
  local apt=$1 f n=0
  rm -rf "$apt" && mkdir -p "$apt/lists/partial" "$apt/sources.list.d" "$apt/cache/archives/partial"
  : >"$apt/sources.list"
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    # Keep deb822 stanzas of plain release suites (drop -security/-updates ones, whose names differ).
    awk -v suites="$SUITES" 'BEGIN { RS = ""; ORS = "\n\n" }
      {
        keep = 0; out = ""; n = split($0, L, "\n")
        for (i = 1; i <= n; i++) {
          if (L[i] ~ /^Suites:/) {
            m = split(substr(L[i], 8), S, /[ \t]+/)
            for (j = 1; j <= m; j++) if (S[j] ~ /^[a-z]+$/) keep = 1
            L[i] = "Suites: " suites
          } else if (L[i] ~ /^Types:/) {
            if (L[i] !~ /(^|[ \t])deb([ \t]|$)/) { keep = -1 } else { L[i] = "Types: deb" }
          }
          if (L[i] !~ /^#/) out = out L[i] "\n"
        }
        if (keep == 1) { sub(/\n$/, "", out); print out }
      }' "$f" >"$apt/sources.list.d/$(basename "$f")"
    [ -s "$apt/sources.list.d/$(basename "$f")" ] && n=$((n + 1))
  done
  if [ -f /etc/apt/sources.list ]; then
    local s
    # One-line format: deb [opts] URI SUITE COMPONENTS...; keep plain release suites only.
    while read -r line; do
      for s in $SUITES; do
        # shellcheck disable=SC2001
        echo "$line" | sed -E "s/^(deb( \[[^]]*\])? [^ ]+) [a-z]+ /\1 $s /"
      done
    done < <(grep -E '^deb( \[[^]]*\])? [^ ]+ [a-z]+ ' /etc/apt/sources.list || true) >"$apt/sources.list"
    [ -s "$apt/sources.list" ] && n=$((n + 1))
  fi
  [ "$n" -gt 0 ] || unavailable "no Debian apt sources found in /etc/apt to derive a private list from"
}

fetch_headers() {
  local apt=$CACHE/apt t0=$SECONDS
  say "fetching Kokkos 4.5.1 / Kokkos Kernels 4.5.1 / Kokkos 5.2.2 headers (Debian .debs, about 2 MB, once)"
  if ! command -v apt-get >/dev/null || ! command -v dpkg-deb >/dev/null; then
    unavailable "apt-get and dpkg-deb are needed"
  fi
  mkdir -p "$CACHE"
  make_apt_list "$apt"
  local opts=(-o "Dir::Etc::SourceList=$apt/sources.list" -o "Dir::Etc::SourceParts=$apt/sources.list.d"
    -o "Dir::State::Lists=$apt/lists" -o "Dir::Cache=$apt/cache" -o "Dir::Cache::archives=$apt/cache/archives"
    -o "Debug::NoLocking=1" -o "APT::Get::List-Cleanup=0")
  [ "$(id -u)" = 0 ] && opts+=(-o "APT::Sandbox::User=root")
  apt-get "${opts[@]}" update -q >"$apt/update.log" 2>&1 \
    || unavailable "apt-get update of the private list ($apt) failed: see $apt/update.log" "needs the network"
  local spec name glob want ver debs=() p
  for spec in "${PKGS[@]}"; do
    IFS='|' read -r name glob want <<<"$spec"
    ver=$(apt-cache "${opts[@]}" madison "$name" 2>/dev/null | awk -F'|' '{gsub(/ /, "", $2); print $2}' |
      while read -r v; do
        # shellcheck disable=SC2254
        case "$v" in $glob) echo "$v"; break ;; esac
      done)
    [ -n "$ver" ] || unavailable "no $name $glob in Debian suites '$SUITES'" \
      "versions seen: $(apt-cache "${opts[@]}" madison "$name" 2>/dev/null | awk -F'|' '{print $2}' | tr -d ' ' | tr '\n' ' ')"
    debs+=("$name=$ver")
  done
  rm -rf "$apt/debs" && mkdir -p "$apt/debs"
  (cd "$apt/debs" && apt-get "${opts[@]}" download -q "${debs[@]}" >"$apt/download.log" 2>&1) \
    || unavailable "apt-get download ${debs[*]} failed: see $apt/download.log"
  local tmp4=$ROOT4.tmp tmp5=$ROOT5.tmp
  rm -rf "$tmp4" "$tmp5" && mkdir -p "$tmp4" "$tmp5"
  for p in "$apt"/debs/*.deb; do
    case "$(basename "$p")" in
      libkokkos-dev_*) dpkg-deb -x "$p" "$tmp5" ;;
      *) dpkg-deb -x "$p" "$tmp4" ;;
    esac
  done
  for spec in "${PKGS[@]}"; do
    IFS='|' read -r name glob want <<<"$spec"
    case "$name" in libkokkos-dev) p=$tmp5 ;; *) p=$tmp4 ;; esac
    [ -f "$p/$want" ] || unavailable "$name does not hold $want (layout changed?)"
  done
  printf '%s\n' "${debs[@]}" >"$tmp4/PACKAGES"
  printf '%s\n' "${debs[@]}" >"$tmp5/PACKAGES"
  rm -rf "$ROOT4" "$ROOT5"
  mv "$tmp4" "$ROOT4" && mv "$tmp5" "$ROOT5"
  rm -rf "$apt/lists" "$apt/cache" # 30 MB of package lists, not needed once unpacked
  say "cached in $CACHE in $((SECONDS - t0)) s: $(paste -sd' ' "$ROOT4/PACKAGES")"
}

if [ -f "$ROOT4/PACKAGES" ] && [ -f "$ROOT5/PACKAGES" ]; then
  [ "$VERBOSE" = 1 ] && say "using cached headers in $CACHE"
else
  fetch_headers
fi
K4=$ROOT4/usr/include/kokkos
KK4=$ROOT4/usr/include/trilinos
K5=$ROOT5/usr/include/kokkos
# Kokkos Kernels 4.5.1 as it would be configured on this Kokkos 5.2.2, derived once from the package:
#  - View::stride_N() is gone in Kokkos 5 (KK 5.0 made the same change): stride_N() -> stride(N);
#  - the package's ETI lists name Kokkos::Serial (its Kokkos is Serial-only), which this Kokkos 5.2.2
#    lacks: instantiate for Kokkos::OpenMP instead (KokkosKernels_config.h, generated_specializations_hpp);
#  - Kokkos::StaticCrsGraph left Kokkos in 5.0 (KK 5 carries its own): KokkosSparse gets Kokkos 4.5.1's.
KK5=$CACHE/kokkos-kernels-4.5.1-on-kokkos-5.2.2
if [ ! -f "$KK5/DERIVED.2" ] && { [ -z "$ONLY" ] || [ "$ONLY" = 5 ]; }; then
  rm -rf "$KK5.tmp" && cp -r "$KK4" "$KK5.tmp"
  grep -rlE 'stride_[0-7]\(\)' "$KK5.tmp" | xargs -r sed -i -E 's/\bstride_([0-7])\(\)/stride(\1)/g'
  sed -i -e 's|^#define KOKKOSKERNELS_INST_EXECSPACE_SERIAL$|/* #undef KOKKOSKERNELS_INST_EXECSPACE_SERIAL */|' \
    -e 's|^/\* #undef KOKKOSKERNELS_INST_EXECSPACE_OPENMP \*/$|#define KOKKOSKERNELS_INST_EXECSPACE_OPENMP|' \
    "$KK5.tmp/KokkosKernels_config.h"
  grep -q '^#define KOKKOSKERNELS_INST_EXECSPACE_OPENMP$' "$KK5.tmp/KokkosKernels_config.h" ||
    unavailable "KokkosKernels_config.h of $ROOT4 is not as expected: delete $CACHE to fetch it anew"
  find "$KK5.tmp/generated_specializations_hpp" -name '*.hpp' -exec sed -i 's/Kokkos::Serial\b/Kokkos::OpenMP/g' {} +
  mkdir -p "$KK5.tmp/impl"
  cp "$K4/Kokkos_StaticCrsGraph.hpp" "$KK5.tmp/"
  cp "$K4/impl/Kokkos_StaticCrsGraph_factory.hpp" "$KK5.tmp/impl/"
  echo "derived from $KK4: stride_N() -> stride(N); ETI for Kokkos::OpenMP instead of Kokkos::Serial;" \
    "Kokkos_StaticCrsGraph.hpp from Kokkos 4.5.1" >"$KK5.tmp/DERIVED.2"
  rm -rf "$KK5" && mv "$KK5.tmp" "$KK5"
fi

# ---------------------------------------------------------------- translation units
WORK=$(mktemp -d "${TMPDIR:-/tmp}/tlsph-compat.XXXXXX")
# shellcheck disable=SC2317
cleanup() { if [ "$KEEP" = 1 ]; then say "work files kept in $WORK"; else rm -rf "$WORK"; fi; }
trap cleanup EXIT
mkdir -p "$WORK/tu" "$WORK/gen" "$WORK/log"

cd "$TOP"
shopt -s nullglob
JOBLIST=$WORK/jobs.txt
: >"$JOBLIST"
add() { # label, translation unit to compile
  local v
  for v in 4 5; do
    [ -z "$ONLY" ] || [ "$ONLY" = "$v" ] || continue
    printf '%s\t%s\t%s\n' "$v" "$1" "$2" >>"$JOBLIST"
  done
}
for f in src/*.cpp src/app/*.cpp perf/*.cpp tests/host_*.cpp; do add "$f" "$TOP/$f"; done
for f in src/*.cpp.in; do # configure_file templates: @VAR@ -> a dummy string
  g=$WORK/gen/$(basename "${f%.in}")
  sed -E 's/@[A-Za-z_][A-Za-z0-9_]*@/compat-dummy/g' "$f" >"$g"
  add "$f" "$g"
done
for f in tests/tst*.hpp; do # through tests/BackendTest.cpp.in, as CMake does, once per backend
  n=$(basename "${f%.hpp}")
  for b in Serial OpenMP; do
    t=$WORK/tu/${n}_$b.cpp
    if [ -f tests/BackendTest.cpp.in ]; then
      sed -e "s|@TEST_BACKEND@|$b|g" -e "s|@TEST_EXECSPACE@|Kokkos::$b|g" \
        -e "s|@TEST_MEMSPACE@|Kokkos::Device<Kokkos::$b, Kokkos::$b::memory_space>|g" \
        -e "s|@TEST_HEADER@|$TOP/$f|g" tests/BackendTest.cpp.in >"$t"
    else
      printf '#include <Kokkos_Core.hpp>\n#define TEST_EXECSPACE Kokkos::%s\n#define TEST_MEMSPACE Kokkos::HostSpace\n#define TEST_CATEGORY %s\n#include "%s"\n' \
        "$b" "$b" "$TOP/$f" >"$t"
    fi
  done
  add "$f" "$WORK/tu/${n}_@BACKEND@.cpp"
done
while IFS= read -r f; do
  h=${f#include/}
  t=$WORK/tu/hdr_$(echo "$h" | tr '/.' '__').cpp
  printf '#include <%s>\n' "$h" >"$t"
  add "$f" "$t"
done < <(find include/tlsph -name '*.hpp' | LC_ALL=C sort)
# Probes: the headers found are the intended ones (no Kokkos 3.4.1 from elsewhere).
cat >"$WORK/tu/probe4.cpp" <<'EOF'
#include <Kokkos_Core.hpp>
#include <KokkosKernels_config.h>
static_assert(KOKKOS_VERSION == 40501, "expected the Kokkos 4.5.1 headers");
static_assert(KOKKOSKERNELS_VERSION == 40501, "expected the Kokkos Kernels 4.5.1 headers");
EOF
cat >"$WORK/tu/probe5.cpp" <<'EOF'
#include <Kokkos_Core.hpp>
#include <KokkosKernels_config.h>
static_assert(KOKKOS_VERSION == 50202, "expected the Kokkos 5.2.2 headers");
static_assert(KOKKOSKERNELS_VERSION == 40501, "expected the (adapted) Kokkos Kernels 4.5.1 headers");
EOF
NFILES=$(cut -f2 "$JOBLIST" | sort -u | wc -l)

# ---------------------------------------------------------------- one compile (run through xargs -P)
# shellcheck disable=SC2317
compile_one() { # $1 version, $2 label, $3 translation unit; writes $WORK/log/<id>.{log,res}
  local v=$1 label=$2 tu=$3 id flags res first
  id=$v.$(echo "$label" | tr '/.' '__')
  if [ "$v" = 4 ]; then
    tu=${tu//@BACKEND@/Serial} # Kokkos 4.5.1 here is configured Serial-only
    flags=(-std=c++17 -isystem "$K4" -isystem "$KK4")
  else
    tu=${tu//@BACKEND@/OpenMP} # Kokkos 5.2.2 here is configured OpenMP-only
    flags=(-std=c++20 -fopenmp -isystem "$K5" -isystem "$KK5")
  fi
  # shellcheck disable=SC2086
  if "$CXX" -fsyntax-only "${flags[@]}" -Wall -Wextra -I"$TOP/include" -I"$TOP/tests" -I"$TOP/src" \
    -isystem /usr/include/hdf5/serial \
    -DTLSPH_SOURCE_DIR=\"compat-dummy\" -DTLSPH_BINARY_DIR=\"compat-dummy\" -DTLSPH_EXE=\"compat-dummy\" \
    ${TLSPH_COMPAT_CXXFLAGS:-} "$tu" >"$WORK/log/$id.log" 2>&1; then
    res=PASS
  else
    res=FAIL
  fi
  first=$(grep -m1 -E 'error:' "$WORK/log/$id.log" || true)
  if [ "$res" = FAIL ] && [ "$v" = 5 ] && [[ "$first" == "$KK5"/* ]]; then
    res=SKIP # the first error is inside the Kokkos Kernels 4.5.1 headers: KK 4.5.1 on Kokkos 5
  fi
  first=${first//"$TOP/"/}
  first=${first//"$KK4/"/KokkosKernels-4.5.1:}
  first=${first//"$KK5/"/KokkosKernels-4.5.1-adapted:}
  first=${first//"$K4/"/Kokkos-4.5.1:}
  first=${first//"$K5/"/Kokkos-5.2.2:}
  first=${first//"$WORK/"/}
  printf '%s\t%s\t%s\t%s\n' "$res" "$v" "$label" "$first" >"$WORK/log/$id.res"
}
export -f compile_one
export WORK TOP CXX K4 KK4 K5 KK5 TLSPH_COMPAT_CXXFLAGS

# Probes first: a wrong header set makes every other result meaningless.
for v in 4 5; do
  [ -z "$ONLY" ] || [ "$ONLY" = "$v" ] || continue
  compile_one "$v" "probe$v" "$WORK/tu/probe$v.cpp"
  if grep -q '^FAIL' "$WORK/log/$v.probe$v.res"; then
    cat "$WORK/log/$v.probe$v.log" >&2
    unavailable "the cached headers in $CACHE do not compile as expected: delete that folder to fetch them anew"
  fi
done

say "checking $NFILES files against$([ "$ONLY" != 5 ] && echo " Kokkos 4.5.1 + KK 4.5.1 (c++17)")$([ -z "$ONLY" ] && echo " and")$([ "$ONLY" != 4 ] && echo " Kokkos 5.2.2 (c++20, OpenMP)"), $JOBS at a time"
tr '\t\n' '\0\0' <"$JOBLIST" | xargs -0 -n3 -P"$JOBS" bash -c 'compile_one "$@"' _ || true

# ---------------------------------------------------------------- report
status=0
total_fail=0
for v in 4 5; do
  [ -z "$ONLY" ] || [ "$ONLY" = "$v" ] || continue
  [ "$v" = 4 ] && name=kokkos-4.5.1 || name=kokkos-5.2.2
  pass=0 fail=0 skip=0 depr=0
  while IFS=$'\t' read -r v2 label tu; do
    [ "$v2" = "$v" ] || continue
    id=$v.$(echo "$label" | tr '/.' '__')
    if [ ! -f "$WORK/log/$id.res" ]; then
      echo "FAIL [$name] $label: the compiler did not run"
      fail=$((fail + 1))
      continue
    fi
    IFS=$'\t' read -r res _ _ first <"$WORK/log/$id.res"
    grep -q 'Wdeprecated-declarations' "$WORK/log/$id.log" && depr=$((depr + 1))
    case "$res" in
      PASS) pass=$((pass + 1)) ;;
      SKIP)
        skip=$((skip + 1))
        echo "SKIP [$name] $label: uses a part of Kokkos Kernels 4.5.1 that does not compile on Kokkos 5 ($first)"
        ;;
      *)
        fail=$((fail + 1))
        echo "FAIL [$name] $label: ${first:-see the compiler output (--keep --verbose)}"
        ;;
    esac
    if [ "$VERBOSE" = 1 ] && [ "$res" != PASS ]; then sed 's/^/    /' "$WORK/log/$id.log" | head -40; fi
  done <"$JOBLIST"
  [ "$depr" -gt 0 ] && say "$name: $depr files use deprecated Kokkos API (-Wdeprecated-declarations; run with --keep to read)"
  if [ "$v" = 5 ]; then echo "$name: $pass passed, $fail failed, $skip skipped"; else echo "$name: $pass passed, $fail failed"; fi
  total_fail=$((total_fail + fail))
done
[ "$total_fail" -gt 0 ] && status=1
say "took $(awk -v a="$T0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }') s"
exit $status
