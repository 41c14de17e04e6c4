#!/usr/bin/env bash
# The test command of the README: installs missing Debian packages, configures the `release`
# preset (build/release), builds everything and runs the whole test suite with ctest.
# Idempotent: re-running reuses build/release.
# SLOSH_SUNDIALS=optimized: the same against SUNDIALS built with -O2 from Debian's source
# (scripts/build-sundials.sh), in preset release-optsundials (build/release-optsundials).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

preset=release
if [ "${SLOSH_SUNDIALS:-debian}" = optimized ]; then
  preset=release-optsundials
fi
bash scripts/install-deps.sh
bash scripts/configure.sh "$preset"
cmake --build --preset "$preset"
ctest --preset "$preset"
