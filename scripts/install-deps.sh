#!/usr/bin/env bash
# Install the Debian packages auvplan needs, when they are missing.
# Idempotent: when everything is present it does nothing (no apt-get at all).
# Uses sudo when not run as root. Debian 12 (bookworm).
set -euo pipefail

# Build tools, libraries, what the figures and replay need, and the style check (clang-format).
PACKAGES=(
  g++ make cmake ninja-build pkg-config ccache git
  libompl-dev libfcl-dev coinor-libipopt-dev libeigen3-dev libboost-dev
  libyaml-cpp-dev libgtest-dev libgmock-dev nlohmann-json3-dev libfmt-dev libcli11-dev
  libnlopt-cxx-dev
  libassimp-dev liboctomap-dev
  pybind11-dev python3-dev python3-pytest
  slurm-wlm munge
  python3 python3-matplotlib python3-numpy python3-yaml
  chromium
  clang-format
)
# npm builds the replay bundle (three.js + esbuild, tools/replay) and its test. Debian's npm
# (which brings Node.js) is asked for only when no npm is on PATH: a machine with another
# Node.js distribution's npm keeps it (Debian's npm package would conflict with it).
if ! command -v npm >/dev/null 2>&1; then
  PACKAGES+=(npm)
fi
# Extra packages can be asked for by the caller.
PACKAGES+=("$@")

missing=()
for pkg in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Abbrev}' "$pkg" 2>/dev/null || true)
  [[ "$status" == ii* ]] || missing+=("$pkg")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=()
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO=(sudo)
  else
    echo "install-deps: missing packages (${missing[*]}) and not root, and sudo is not available" >&2
    exit 1
  fi
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# sudo resets the environment: DEBIAN_FRONTEND goes through env, or debconf asks on a terminal.
"${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
"${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
