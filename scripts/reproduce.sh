#!/usr/bin/env bash
# The main command of the README: installs missing Debian packages (scripts/install-deps.sh),
# configures the `release` preset (build/release), builds the reproduction examples and runs the
# `reproduce` target: every Vega AVUM case of the thesis (chapters 3 and 4, examples/*.cpp) and
# the same cases with their propellant depleting (depletion, issue #14), four Monte Carlo
# dispersion campaigns of 200 runs (slosh_campaign, into campaign_two_mass/,
# campaign_pendulum/ and, for the 3-D case, campaign_spatial_avum/ and
# campaign_spatial_avum_pid/, docs/campaigns.md), the
# chapter-2 excitation sweep, the TVC loop margins (tvc_margins, into margins/) and the tank
# slosh-mode sweeps (tank_modes, into tanks/) and the ring-baffle sizing (baffle_sizing, into
# baffles/, docs/tanks.md "Damping") and a 3-D AVUM-like burn beyond the thesis (spatial_avum,
# into spatial_avum/) write their CSV files, PNG plots and summaries into
# $SLOSH_RESULTS_DIR (default: results/), and the collected summary table is printed at the end
# (also in results/summary.md). See docs/reproduction.md.
# Options: --update-docs  also copy the report's plots into docs/img/ and regenerate the
#                         summary table of docs/reproduction.md
# Idempotent: re-running reuses build/release and overwrites the results.
# SLOSH_SUNDIALS=optimized: the same against SUNDIALS built with -O2 from Debian's source
# (scripts/build-sundials.sh), in preset release-optsundials (build/release-optsundials).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

update_docs=0
for arg in "$@"; do
  case "$arg" in
    --update-docs) update_docs=1 ;;
    -h | --help)
      sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    *)
      echo "reproduce: unknown option '$arg' (try --help)" >&2
      exit 2
      ;;
  esac
done

results="${SLOSH_RESULTS_DIR:-results}"
case "$results" in
  /*) ;;
  *) results="$(pwd)/$results" ;;
esac

preset=release
if [ "${SLOSH_SUNDIALS:-debian}" = optimized ]; then
  preset=release-optsundials
fi

start=$(date +%s)
bash scripts/install-deps.sh
bash scripts/configure.sh "$preset" -DSLOSH_RESULTS_DIR="$results"
mkdir -p "$results"
cmake --build --preset "$preset" --target reproduce

if [ "$update_docs" -eq 1 ]; then
  mkdir -p docs/img
  copied=0
  # depletion_*: the propellant-depletion cases (docs/reproduction.md, "Propellant depletion").
  for prefix in two_mass_lyapunov four_mass_lyapunov two_mass_lqr_ours pendulum_lqr pendulum_lyapunov depletion; do
    for png in "$results/${prefix}"_*.png; do
      [ -e "$png" ] || continue
      cp "$png" docs/img/
      copied=$((copied + 1))
    done
  done
  for png in "$results"/margins/bode_*.png "$results"/margins/nichols_*.png; do
    [ -e "$png" ] || continue
    cp "$png" docs/img/
    copied=$((copied + 1))
  done
  # tank_modes sweeps (cylinder, sphere, capsule): docs/tanks.md, "The tank_modes program".
  for png in "$results"/tanks/tank_*.png; do
    [ -e "$png" ] || continue
    cp "$png" docs/img/
    copied=$((copied + 1))
  done
  # Ring-baffle sizing (baffle_sizing): docs/tanks.md, "Sizing baffles for margins".
  for png in "$results"/baffles/baffle_*.png; do
    [ -e "$png" ] || continue
    cp "$png" docs/img/
    copied=$((copied + 1))
  done
  # The 3-D AVUM-like burn (spatial_avum, beyond the thesis): docs/reproduction.md.
  for png in "$results"/spatial_avum/spatial_avum_*.png; do
    [ -e "$png" ] || continue
    cp "$png" docs/img/
    copied=$((copied + 1))
  done
  # Swirl of a spherical pendulum tank (swirl, beyond the thesis): docs/reproduction.md.
  for png in "$results"/swirl/swirl_*.png; do
    [ -e "$png" ] || continue
    cp "$png" docs/img/
    copied=$((copied + 1))
  done
  # Dispersion campaigns (slosh_campaign, 200 runs each): docs/campaigns.md, as campaign_*.png.
  for png in "$results"/campaign_two_mass/*.png "$results"/campaign_pendulum/*.png; do
    [ -e "$png" ] || continue
    cp "$png" "docs/img/campaign_$(basename "$png")"
    copied=$((copied + 1))
  done
  echo "reproduce: copied $copied plots into docs/img/"
  # The summary table of docs/reproduction.md, section 3 (checked by ctest doc.reproduction_summary).
  "build/$preset/examples/reproduce_summary" "$results" --update-doc docs/reproduction.md
fi
echo "reproduce: results are in $results ($(($(date +%s) - start)) s in total)"
