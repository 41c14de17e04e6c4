#!/usr/bin/env bash
# Runs the work-precision program and plots it (docs/benchmarks.md):
#   bash benchmarks/work_precision.sh [path/to/work_precision] [repeats]
# Writes docs/img/work_precision.csv and docs/img/work_precision.png; with the Python module
# built (build/release/python) and scipy installed, also scipy LSODA's curve
# (docs/img/work_precision_lsoda.csv, benchmarks/python/bench_lsoda.py).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
exe="${1:-$root/build/release/benchmarks/work_precision}"
repeats="${2:-3}"
mkdir -p "$root/docs/img"
"$exe" "$root/docs/img/work_precision.csv" "$repeats"
lsoda_csv=""
python_dir="$(dirname "$exe")/../python"
if [ -d "$python_dir/slosh" ] && /usr/bin/python3 -c 'import scipy' 2>/dev/null; then
  lsoda_csv="$root/docs/img/work_precision_lsoda.csv"
  PYTHONPATH="$python_dir" /usr/bin/python3 "$root/benchmarks/python/bench_lsoda.py" \
    --repeats "$repeats" --bench-burn '' --csv "$lsoda_csv"
else
  echo "work_precision: no Python module at $python_dir or no scipy: the plot has no LSODA curve"
fi
gnuplot -e "csv='$root/docs/img/work_precision.csv'; png='$root/docs/img/work_precision.png'; lsoda='$lsoda_csv'" \
  "$root/benchmarks/work_precision.gp"
echo "work_precision: wrote $root/docs/img/work_precision.png"
