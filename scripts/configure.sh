#!/usr/bin/env bash
# Configures a CMake preset (default: release) into build/<preset>. On a first configure it
# uses Ninja when installed (else the preset's default, Unix Makefiles) and ccache as the
# compiler launcher when installed; neither is required. An existing build directory keeps
# the generator it was created with.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

preset="${1:-release}"
shift || true
args=()
if [ ! -f "build/${preset}/CMakeCache.txt" ] && command -v ninja >/dev/null 2>&1; then
  args+=(-G Ninja)
fi
if command -v ccache >/dev/null 2>&1; then
  args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake --preset "$preset" "${args[@]}" "$@"
