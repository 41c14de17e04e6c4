#!/usr/bin/env bash
# Runs the work-precision program and plots it (docs/benchmarks.md):
#   bash benchmarks/work_precision.sh [path/to/work_precision] [repeats]
# Writes docs/img/work_precision.csv and docs/img/work_precision.png.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
exe="${1:-$root/build/release/benchmarks/work_precision}"
repeats="${2:-3}"
mkdir -p "$root/docs/img"
"$exe" "$root/docs/img/work_precision.csv" "$repeats"
gnuplot -e "csv='$root/docs/img/work_precision.csv'; png='$root/docs/img/work_precision.png'" \
  "$root/benchmarks/work_precision.gp"
echo "work_precision: wrote $root/docs/img/work_precision.png"
