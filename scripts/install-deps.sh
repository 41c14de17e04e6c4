#!/usr/bin/env bash
# Installs the Debian 12 packages slosh needs, but only those that are missing (checked with
# dpkg -s), so running it again is a no-op. Uses sudo when not root (and sudo exists).
set -euo pipefail

packages=(
  cmake g++ make
  libeigen3-dev libsundials-dev libgtest-dev libbenchmark-dev
  gnuplot-nox libcli11-dev nlohmann-json3-dev
  ninja-build ccache
  python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib python3-venv
  libopenmpi-dev openmpi-bin
)

missing=()
for p in "${packages[@]}"; do
  # dpkg -s also succeeds for removed-but-not-purged packages: require "install ok installed".
  status="$(dpkg -s "$p" 2>/dev/null || true)"
  if [[ "$status" != *"Status: install ok installed"* ]]; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

as_root=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    as_root=(sudo)
  else
    echo "install-deps: missing packages (${missing[*]}) and not root, no sudo: install them" \
         "as root with: apt-get install ${missing[*]}" >&2
    exit 1
  fi
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update
"${as_root[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
