#!/usr/bin/env bash
# Configures a CMake preset (default: release) into build/<preset>. On a first configure it
# uses Ninja when installed (else the preset's default, Unix Makefiles) and ccache as the
# compiler launcher when installed; neither is required. An existing build directory keeps
# the generator it was created with.
# SLOSH_SUNDIALS=optimized (default: debian, Debian's libsundials-dev) builds SUNDIALS with -O2
# from Debian's source (scripts/build-sundials.sh, into $SLOSH_SUNDIALS_PREFIX, default
# build/sundials-optimized) and configures the preset's optimized-SUNDIALS twin instead:
# release becomes release-optsundials (build/release-optsundials), so build/release is never
# switched (docs/development.md, "Optimized SUNDIALS").
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

preset="${1:-release}"
shift || true

sundials="${SLOSH_SUNDIALS:-debian}"
case "$sundials" in
  debian | optimized) ;;
  *)
    echo "configure: SLOSH_SUNDIALS='$sundials': use 'debian' (the default) or 'optimized'" >&2
    exit 2
    ;;
esac
case "$preset" in
  *-optsundials)
    if [ "${SLOSH_SUNDIALS:-}" = debian ]; then
      echo "configure: preset $preset uses the optimized SUNDIALS, but SLOSH_SUNDIALS=debian" >&2
      exit 2
    fi
    sundials=optimized
    ;;
  *)
    if [ "$sundials" = optimized ]; then
      if ! grep -qF "\"name\": \"${preset}-optsundials\"" CMakePresets.json; then
        echo "configure: SLOSH_SUNDIALS=optimized: preset $preset has no optimized-SUNDIALS" \
             "twin ${preset}-optsundials in CMakePresets.json (there is release-optsundials)" >&2
        exit 2
      fi
      preset="${preset}-optsundials"
      echo "configure: SLOSH_SUNDIALS=optimized: configuring preset $preset (build/$preset)"
    fi
    ;;
esac

args=()
if [ ! -f "build/${preset}/CMakeCache.txt" ] && command -v ninja >/dev/null 2>&1; then
  args+=(-G Ninja)
fi
if command -v ccache >/dev/null 2>&1; then
  args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
sundials_dir=""
if [ "$sundials" = optimized ]; then
  bash scripts/build-sundials.sh
  sundials_dir="$(bash scripts/build-sundials.sh --print-dir)"
  # On the command line, so that it wins over the preset's default and over a SUNDIALS_DIR
  # cached by an earlier configure (with another SLOSH_SUNDIALS_PREFIX). Installed programs
  # find the libraries through the install RPATH (<prefix>/lib).
  args+=("-DSUNDIALS_DIR=$sundials_dir" "-DCMAKE_INSTALL_RPATH=${sundials_dir%/cmake/sundials}")
fi
cmake --preset "$preset" "${args[@]}" "$@"
if [ -n "$sundials_dir" ]; then
  cached="$(sed -n 's/^SUNDIALS_DIR:[A-Z]*=//p' "build/${preset}/CMakeCache.txt")"
  if [ "$cached" != "$sundials_dir" ]; then
    echo "configure: build/$preset uses SUNDIALS from '$cached', not the optimized build" \
         "'$sundials_dir'" >&2
    exit 1
  fi
  echo "configure: build/$preset uses the optimized SUNDIALS in $sundials_dir"
fi
