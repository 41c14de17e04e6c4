#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# ctest checks of the output sets of slosh_campaign, tvc_margins and tank_modes (issue #26,
# "Output you can trust"; examples/CMakeLists.txt, tests example.output.*):
#
#   output_check.sh <mode> <program> <out dir> [campaign spec]
#
# stale_campaign  a campaign with envelopes, trajectories and plots, then one with
#                 --no-envelopes into the same folder: nothing of the first stays (no
#                 envelopes.csv, no envelope PNG, no trajectories/); a foreign file does.
# stale_tank      a tank_modes sweep with plots, then the same sweep with --no-plots: its PNGs
#                 (of the previous sweep) are gone, another sweep's files stay.
# xfsz_campaign   a campaign, then another under `ulimit -f` (SIGXFSZ part-way through its
#                 files): exit status 153, the first campaign's files unchanged, no temporary.
# xfsz_tank       the same for a tank_modes sweep.
# term_tvc        SIGTERM to tvc_margins at a few moments (and while gnuplot runs): exit status
#                 143 (or 0 when it had finished), the previous set unchanged, no temporary, no
#                 gnuplot left running.
# term_campaign   SIGTERM to a campaign while its gnuplot runs (exit status 143), SIGHUP during
#                 its runs (129): the previous set unchanged, no temporary, no gnuplot. (The
#                 first SIGINT/SIGTERM during the runs writes a partial set: example.campaign.
#                 interrupt.)
set -u
mode=$1 exe=$2 out=$3 spec=${4:-}

fail() {
  echo "FAIL ($mode): $*" >&2
  exit 1
}

# Every entry below $1 with a checksum of each file: equal listings are equal folders.
snapshot() {
  (cd "$1" && {
    find . -mindepth 1 -type d -printf '%p/\n'
    find . -type f -exec md5sum {} +
  } | sort)
}

# No temporary of any writer (a hidden entry, a .tmp or .part file) below $1.
no_temporaries() {
  local left
  left=$(cd "$1" && find . -mindepth 1 \( -name '.*' -o -name '*.tmp' -o -name '*.part' \) -print)
  [ -z "$left" ] || fail "temporaries left in $1: $left"
}

# No process whose command line names $1 (gnuplot gets the folder as its dir= variable).
no_children() {
  local pids
  sleep 0.2
  pids=$(pgrep -f -- "$1" | grep -v "^$$\$" || true)
  if [ -n "$pids" ]; then
    ps -o pid,ppid,args -p $pids >&2 || true
    fail "processes still running with $1 on their command line: $pids"
  fi
}

# Runs "$@" in the background, sends signal $2 after $1 s, or ($1 = gnuplot) as soon as a
# gnuplot with $out on its command line runs; sets rc to the exit status.
signal_run() {
  local delay=$1 sig=$2
  shift 2
  "$@" >"$out.log" 2>&1 &
  local pid=$!
  if [ "$delay" = gnuplot ]; then
    for _ in $(seq 1 600); do
      pgrep -f -- "gnuplot.*$out" >/dev/null && break
      kill -0 $pid 2>/dev/null || break
      sleep 0.05
    done
  else
    sleep "$delay"
  fi
  kill -"$sig" $pid 2>/dev/null
  wait $pid
  rc=$?
}

rm -rf "$out" "$out.log"
mkdir -p "$out"
small=(--spec "$spec" --runs 8 --t-end 60 --threads 2 --quiet)
case $mode in
  stale_campaign)
    "$exe" "${small[@]}" --save-trajectories 2 --out "$out/c" >"$out.log" 2>&1 ||
      fail "first campaign: exit status $? ($(cat "$out.log"))"
    [ -f "$out/c/envelopes.csv" ] && [ -d "$out/c/trajectories" ] || fail "first campaign incomplete"
    echo mine >"$out/c/notes.txt"
    "$exe" "${small[@]}" --seed 7 --no-envelopes --out "$out/c" >"$out.log" 2>&1 ||
      fail "second campaign: exit status $? ($(cat "$out.log"))"
    [ ! -e "$out/c/envelopes.csv" ] || fail "envelopes.csv of the first campaign left"
    [ ! -e "$out/c/trajectories" ] || fail "trajectories/ of the first campaign left"
    ls "$out/c" | grep -q '_envelope_' && fail "envelope PNGs of the first campaign left: $(ls "$out/c")"
    grep -q '"seed": 7' "$out/c/summary.json" || fail "summary.json is not the second campaign's"
    [ "$(cat "$out/c/notes.txt")" = mine ] || fail "a foreign file was touched"
    no_temporaries "$out/c"
    ;;
  stale_tank)
    sweep=(--shape cylinder --radius 1 --sweep-fill 5)
    "$exe" "${sweep[@]}" --name other --no-plots --out "$out/t" >/dev/null || fail "sweep other"
    "$exe" "${sweep[@]}" --out "$out/t" >"$out.log" 2>&1 || fail "sweep with plots: $(cat "$out.log")"
    if command -v gnuplot >/dev/null; then
      [ -f "$out/t/tank_cylinder_frequency.png" ] || fail "no PNG written"
    fi
    "$exe" "${sweep[@]}" --modes 2 --no-plots --out "$out/t" >/dev/null || fail "sweep --no-plots"
    [ "$(ls "$out/t")" = "$(printf 'tank_cylinder.csv\ntank_other.csv')" ] ||
      fail "expected tank_cylinder.csv and tank_other.csv only: $(ls -a "$out/t")"
    grep -q omega_3 "$out/t/tank_cylinder.csv" && fail "tank_cylinder.csv is not the last sweep's"
    no_temporaries "$out/t"
    ;;
  xfsz_campaign | xfsz_tank)
    if [ "$mode" = xfsz_campaign ]; then
      # runs.csv of 8 runs is about 5 kB, envelopes.csv about 60 kB: 16 kB lets runs.csv through
      # and stops in envelopes.csv (before: the new runs.csv beside the old summary.json).
      first=("$exe" "${small[@]}" --no-plots --out "$out/x")
      second=("$exe" "${small[@]}" --seed 9 --no-plots --out "$out/x")
      limit=16
    else
      first=("$exe" --shape cylinder --radius 1 --sweep-fill 4 --no-plots --out "$out/x")
      second=("$exe" --shape cylinder --radius 1 --sweep-fill 400 --modes 3 --no-plots --out "$out/x")
      limit=8
    fi
    "${first[@]}" >"$out.log" 2>&1 || fail "first run: exit status $? ($(cat "$out.log"))"
    before=$(snapshot "$out/x")
    bash -c 'ulimit -c 0; ulimit -f '"$limit"'; exec "$@"' limited "${second[@]}" >"$out.log" 2>&1
    rc=$?
    [ $rc -eq 153 ] || fail "exit status $rc under ulimit -f $limit, expected 153 (SIGXFSZ): $(cat "$out.log")"
    [ "$(snapshot "$out/x")" = "$before" ] || fail "the previous set changed:
$before
---
$(snapshot "$out/x")"
    no_temporaries "$out/x"
    ;;
  term_tvc)
    "$exe" --out "$out/m" >"$out.log" 2>&1 || fail "first run: exit status $? ($(cat "$out.log"))"
    before=$(snapshot "$out/m")
    for delay in 0.2 0.7 1.2 gnuplot; do
      signal_run $delay TERM "$exe" --out "$out/m"
      [ $rc -eq 143 ] || [ $rc -eq 0 ] || fail "SIGTERM at $delay: exit status $rc, expected 143"
      [ "$(snapshot "$out/m")" = "$before" ] || fail "SIGTERM at $delay (exit status $rc): the set changed"
      no_temporaries "$out/m"
      no_children "$out/m"
      echo "SIGTERM at $delay s: exit status $rc, previous set intact, no temporary, no child"
    done
    ;;
  term_campaign)
    # With trajectories: the staging folder the signal must remove has a folder in it.
    "$exe" "${small[@]}" --save-trajectories 2 --out "$out/c" >"$out.log" 2>&1 ||
      fail "first run: exit status $?"
    before=$(snapshot "$out/c")
    if command -v gnuplot >/dev/null; then
      signal_run gnuplot TERM "$exe" "${small[@]}" --seed 5 --save-trajectories 2 --out "$out/c"
      [ $rc -eq 143 ] || fail "SIGTERM while gnuplot runs: exit status $rc, expected 143 ($(cat "$out.log"))"
      [ "$(snapshot "$out/c")" = "$before" ] || fail "SIGTERM while gnuplot runs: the set changed"
      no_temporaries "$out/c"
      no_children "$out/c"
    else
      echo "gnuplot not installed: the SIGTERM-while-plotting case is skipped"
    fi
    signal_run 1 HUP "$exe" --spec "$spec" --runs 2000 --threads 2 --quiet --seed 5 --out "$out/c"
    [ $rc -eq 129 ] || fail "SIGHUP during the runs: exit status $rc, expected 129 ($(cat "$out.log"))"
    [ "$(snapshot "$out/c")" = "$before" ] || fail "SIGHUP: the set changed"
    no_temporaries "$out/c"
    no_children "$out/c"
    ;;
  *)
    fail "unknown mode"
    ;;
esac
echo "$mode: passed"
rm -rf "$out" "$out.log"
