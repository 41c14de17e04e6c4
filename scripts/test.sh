#!/usr/bin/env bash
# The test command of the README: installs missing Debian packages, configures the `release`
# preset (build/release), builds everything and runs the whole test suite with ctest.
# Idempotent: re-running reuses build/release.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/install-deps.sh
bash scripts/configure.sh release
cmake --build --preset release
ctest --preset release
