#!/usr/bin/env bash
# The main command of the README: installs missing Debian packages, builds the examples in
# Release (preset `release`, build/release) and runs the `reproduce` target, which runs every
# reproduction example (Vega AVUM) and writes its results and plots below results/.
# Idempotent: re-running reuses build/release and overwrites results/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/install-deps.sh
cmake --preset release
mkdir -p results
cmake --build --preset release --target reproduce
echo "reproduce: results are in $(pwd)/results"
