#!/usr/bin/env bash
# Builds an optimized SUNDIALS (CVODES and what it links) from Debian's own source package
# (`apt-get source sundials`, the version of the installed libsundials-dev, Debian's patches
# applied) with -O2 into a prefix that find_package(SUNDIALS 6.4 ... CONFIG) finds.
# Debian 12's libsundials is compiled without optimization (its packaging passes
# -DCMAKE_C_FLAGS=-fcommon, which replaces the build flags); the same source with -O2 gives the
# same results, faster (docs/development.md, "Optimized SUNDIALS"; docs/benchmarks.md 0.5).
#
# Usage: bash scripts/build-sundials.sh [--force] [--print-dir]
#   --force      rebuild even when the prefix already holds a matching build
#   --print-dir  print only the CMake package directory (SUNDIALS_DIR) of the prefix
# Environment (relative paths are taken from the repository root):
#   SLOSH_SUNDIALS_PREFIX   install prefix (default: build/sundials-optimized)
#   SLOSH_SUNDIALS_WORK     download and build folder (default: build/sundials-work)
#   SLOSH_SUNDIALS_VERSION  Debian source version (default: the installed libsundials-dev's
#                           source version, else the newest one apt knows)
#   SLOSH_SUNDIALS_CFLAGS   C flags (default: "-O2 -fcommon"; -fcommon as in Debian's build)
#   SLOSH_SUNDIALS_JOBS     parallel compile jobs (default: 2)
#   SLOSH_DEBIAN_MIRROR     Debian mirror for the deb-src entries (default: the mirrors of the
#                           system's own Debian entries in /etc/apt/sources.list*)
# No system file is changed: the deb-src entries, apt's package lists and its cache live in a
# private folder under the work folder. Idempotent: a prefix whose stamp file
# (slosh-sundials-build.txt) matches the requested build is left as it is.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
repo="$(pwd)"
script_start=$SECONDS

force=0
print_dir=0
for arg in "$@"; do
  case "$arg" in
    --force) force=1 ;;
    --print-dir) print_dir=1 ;;
    -h | --help)
      sed -n '2,23p' "$0" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    *)
      echo "build-sundials: unknown option '$arg' (try --help)" >&2
      exit 2
      ;;
  esac
done

absolute() {  # absolute <path>: the path, taken from the repository root when relative
  case "$1" in
    /*) printf '%s\n' "$1" ;;
    *) printf '%s\n' "$repo/$1" ;;
  esac
}

prefix="$(absolute "${SLOSH_SUNDIALS_PREFIX:-build/sundials-optimized}")"
work="$(absolute "${SLOSH_SUNDIALS_WORK:-build/sundials-work}")"
cflags="${SLOSH_SUNDIALS_CFLAGS:--O2 -fcommon}"
jobs="${SLOSH_SUNDIALS_JOBS:-2}"
cmake_dir="$prefix/lib/cmake/sundials"
stamp="$prefix/slosh-sundials-build.txt"

if [ "$print_dir" -eq 1 ]; then
  printf '%s\n' "$cmake_dir"
  exit 0
fi

say() { echo "build-sundials: $*"; }
die() {
  echo "build-sundials: $*" >&2
  exit 1
}

as_root=()
if [ "$(id -u)" -ne 0 ] && command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
fi

# --- Tools ------------------------------------------------------------------------------------
for tool in cmake cc; do
  command -v "$tool" >/dev/null 2>&1 ||
    die "'$tool' not found: this script needs cmake and a C compiler (gcc)" \
        "(bash scripts/install-deps.sh installs cmake and g++)"
done

# --- Which source version ---------------------------------------------------------------------
version="${SLOSH_SUNDIALS_VERSION:-}"
if [ -z "$version" ]; then
  version="$(dpkg-query -W -f='${source:Version}' libsundials-dev 2>/dev/null || true)"
fi

generator=()
if command -v ninja >/dev/null 2>&1; then
  generator=(-G Ninja)
fi
# Only what slosh links (CMakeLists.txt, SLOSH_SUNDIALS_COMPONENTS: cvodes nvecserial
# sunmatrixdense sunlinsoldense) and what comes with it (the generic library, the other serial
# matrices and linear solvers, the Newton and fixed-point nonlinear solvers CVODES uses): no
# other integrator, no MPI, OpenMP, threads, Fortran, examples or static libraries. The build
# type None adds no flags to CMAKE_C_FLAGS (as in Debian's build, which also uses None).
sundials_options=(
  -DCMAKE_BUILD_TYPE=None
  "-DCMAKE_C_FLAGS=$cflags"
  -DCMAKE_INSTALL_LIBDIR=lib
  -DBUILD_SHARED_LIBS=ON -DBUILD_STATIC_LIBS=OFF
  -DBUILD_CVODES=ON
  -DBUILD_ARKODE=OFF -DBUILD_CVODE=OFF -DBUILD_IDA=OFF -DBUILD_IDAS=OFF -DBUILD_KINSOL=OFF
  -DBUILD_NVECTOR_MANYVECTOR=OFF
  -DBUILD_FORTRAN_MODULE_INTERFACE=OFF -DBUILD_BENCHMARKS=OFF
  -DENABLE_MPI=OFF -DENABLE_OPENMP=OFF -DENABLE_PTHREAD=OFF -DENABLE_LAPACK=OFF
  -DEXAMPLES_ENABLE_C=OFF -DEXAMPLES_ENABLE_CXX=OFF -DEXAMPLES_INSTALL=OFF
)
# The stamp names the recipe; the version is filled in below when it comes from apt.
stamp_text() {  # stamp_text <version>
  printf 'source: Debian sundials %s (apt-get source)\n' "$1"
  printf 'compiler: %s\n' "$(cc --version | head -n 1)"
  printf 'options: %s\n' "${sundials_options[*]}"
}

if [ "$force" -eq 0 ] && [ -n "$version" ] && [ -f "$stamp" ] &&
   [ -f "$cmake_dir/SUNDIALSConfig.cmake" ] && [ "$(cat "$stamp")" = "$(stamp_text "$version")" ]; then
  say "$prefix already holds SUNDIALS $version built with '$cflags': nothing to do (--force rebuilds)"
  exit 0
fi

# Never delete a folder this script did not make.
if [ -d "$prefix" ] && [ -n "$(ls -A "$prefix")" ] && [ ! -f "$stamp" ]; then
  die "$prefix exists, is not empty and was not made by this script (no slosh-sundials-build.txt):" \
      "empty it or choose another SLOSH_SUNDIALS_PREFIX"
fi

# --- Tools to fetch and unpack the source -----------------------------------------------------
command -v apt-get >/dev/null 2>&1 ||
  die "'apt-get' not found: the source comes from Debian's source package (Debian 12)"
# apt-get source unpacks with dpkg-source (package dpkg-dev); install it when missing.
if ! command -v dpkg-source >/dev/null 2>&1; then
  if [ "$(id -u)" -ne 0 ] && [ "${#as_root[@]}" -eq 0 ]; then
    die "'dpkg-source' not found (Debian package dpkg-dev, needed by apt-get source) and not" \
        "root, no sudo: install it as root with: apt-get install dpkg-dev"
  fi
  say "installing dpkg-dev (dpkg-source, needed by apt-get source)"
  export DEBIAN_FRONTEND=noninteractive
  "${as_root[@]}" apt-get install -y --no-install-recommends dpkg-dev ||
    { "${as_root[@]}" apt-get update && "${as_root[@]}" apt-get install -y --no-install-recommends dpkg-dev; } ||
    die "could not install dpkg-dev: install it with apt-get install dpkg-dev"
fi

# --- Debian's source package, through a private apt configuration ----------------------------
apt_dir="$work/apt"
mkdir -p "$apt_dir/lists/partial" "$apt_dir/cache/archives/partial" "$apt_dir/sources"
apt_opts=(
  -o "Dir::Etc::SourceList=$apt_dir/sources.list"
  -o Dir::Etc::SourceParts=/dev/null
  -o "Dir::State::Lists=$apt_dir/lists"
  -o "Dir::Cache=$apt_dir/cache"
)
if [ "$(id -u)" -eq 0 ]; then
  # The private folders belong to root: download as root rather than as the _apt user.
  apt_opts+=(-o APT::Sandbox::User=root)
fi

# shellcheck source=/dev/null
codename="$(. /etc/os-release && printf '%s' "${VERSION_CODENAME:-}")"
[ -n "$codename" ] || die "no VERSION_CODENAME in /etc/os-release: is this Debian?"

# deb-src twins of the system's Debian entries (suites <codename>, -updates, -security), in
# one-line and deb822 (.sources) form; other repositories are left out.
write_sources() {
  local out="$apt_dir/sources.list"
  : >"$out"
  if [ -n "${SLOSH_DEBIAN_MIRROR:-}" ]; then
    printf 'deb-src %s %s main\n' "$SLOSH_DEBIAN_MIRROR" "$codename" >>"$out"
    return
  fi
  local f
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    awk -v c="$codename" '
      $1 == "deb" {
        i = 2; opts = ""
        if ($2 ~ /^\[/) { while (i <= NF && $i !~ /\]$/) { opts = opts $i " "; i++ } opts = opts $i " "; i++ }
        if ($(i + 1) == c || $(i + 1) == c "-updates" || $(i + 1) == c "-security") {
          line = "deb-src " opts; for (j = i; j <= NF; j++) line = line $j " "; print line
        }
      }' "$f" >>"$out"
  done
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    awk -v c="$codename" '
      function flush(   n, m, u, s, i, j, opts) {
        if (types ~ /(^| )deb( |$)/ && uris != "" && enabled != "no") {
          opts = (signed != "" && signed !~ /BEGIN/) ? "[signed-by=" signed "] " : ""
          n = split(uris, u, " "); m = split(suites, s, " ")
          for (i = 1; i <= n; i++) for (j = 1; j <= m; j++)
            if (s[j] == c || s[j] == c "-updates" || s[j] == c "-security")
              print "deb-src " opts u[i] " " s[j] " " comps
        }
        types = uris = suites = comps = signed = enabled = ""
      }
      /^[ \t]*#/ { next }
      /^[ \t]*$/ { flush(); next }
      { key = tolower($1); val = $0; sub(/^[^:]*:[ \t]*/, "", val) }
      key == "types:" { types = val } key == "uris:" { uris = val }
      key == "suites:" { suites = val } key == "components:" { comps = val }
      key == "signed-by:" { signed = val } key == "enabled:" { enabled = tolower(val) }
      END { flush() }' "$f" >>"$out"
  done
  if [ ! -s "$out" ]; then
    printf 'deb-src http://deb.debian.org/debian %s main\n' "$codename" >>"$out"
    printf 'deb-src http://deb.debian.org/debian-security %s-security main\n' "$codename" >>"$out"
  fi
}

src_dir="$apt_dir/sources"
dsc=""
if [ -n "$version" ]; then
  dsc="$src_dir/sundials_${version#*:}.dsc"
fi
if [ -z "$dsc" ] || [ ! -f "$dsc" ]; then
  write_sources
  say "deb-src entries (private, $apt_dir/sources.list):"
  sed 's/^/  /' "$apt_dir/sources.list"
  say "apt-get update (private package lists in $apt_dir/lists)"
  apt-get "${apt_opts[@]}" update >"$apt_dir/update.log" 2>&1 ||
    die "apt-get update of the private deb-src entries failed (see $apt_dir/update.log):" \
        "is a Debian mirror reachable? Set SLOSH_DEBIAN_MIRROR to use another one"
  if [ -z "$version" ]; then
    version="$(apt-cache "${apt_opts[@]}" showsrc sundials 2>/dev/null |
               awk '$1 == "Version:" { print $2 }' | sort -V | tail -n 1)"
    [ -n "$version" ] || die "apt knows no source package 'sundials' (see $apt_dir/update.log)"
    dsc="$src_dir/sundials_${version#*:}.dsc"
  fi
  if [ -f "$dsc" ]; then
    say "using the downloaded source package $dsc"
  else
    say "downloading Debian's source package sundials $version"
    (cd "$src_dir" && apt-get "${apt_opts[@]}" source --download-only "sundials=$version") ||
      die "apt-get source sundials=$version failed: is that version still on the mirror?" \
          "(set SLOSH_SUNDIALS_VERSION, or SLOSH_DEBIAN_MIRROR=http://snapshot.debian.org/archive/debian/<date>)"
  fi
else
  say "using the downloaded source package $dsc"
fi

# Re-check the stamp now that the version is known (it came from apt).
if [ "$force" -eq 0 ] && [ -f "$stamp" ] && [ -f "$cmake_dir/SUNDIALSConfig.cmake" ] &&
   [ "$(cat "$stamp")" = "$(stamp_text "$version")" ]; then
  say "$prefix already holds SUNDIALS $version built with '$cflags': nothing to do (--force rebuilds)"
  exit 0
fi

start=$SECONDS
upstream="${version#*:}"
upstream="${upstream%-*}"
tree="$work/sundials-$upstream"
rm -rf "$tree"
say "unpacking with Debian's patches into $tree"
dpkg-source -x "$dsc" "$tree" >"$work/dpkg-source.log" 2>&1 ||
  die "dpkg-source -x $dsc failed (see $work/dpkg-source.log)"

build="$work/build"
rm -rf "$build"
if [ -f "$stamp" ]; then
  if [ "$force" -eq 1 ]; then
    say "removing the previous build in $prefix (--force)"
  else
    say "removing the previous build in $prefix (its stamp does not match this build)"
  fi
  rm -rf "$prefix"
fi
say "configuring (C flags '$cflags', CVODES only, shared libraries) into $build"
cmake -S "$tree" -B "$build" "${generator[@]}" "-DCMAKE_INSTALL_PREFIX=$prefix" \
      "${sundials_options[@]}" >"$work/configure.log" 2>&1 ||
  die "configuring SUNDIALS failed (see $work/configure.log)"
say "building with $jobs jobs"
cmake --build "$build" -j "$jobs" >"$work/build.log" 2>&1 ||
  die "building SUNDIALS failed (see $work/build.log)"
cmake --install "$build" >"$work/install.log" 2>&1 ||
  die "installing SUNDIALS into $prefix failed (see $work/install.log)"
[ -f "$cmake_dir/SUNDIALSConfig.cmake" ] ||
  die "no $cmake_dir/SUNDIALSConfig.cmake after the install (see $work/install.log)"
stamp_text "$version" >"$stamp"
say "SUNDIALS $version (C flags '$cflags') installed into $prefix: unpack, configure, build" \
    "and install $((SECONDS - start)) s, $((SECONDS - script_start)) s in all; SUNDIALS_DIR=$cmake_dir"
