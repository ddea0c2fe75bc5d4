#!/usr/bin/env bash
# Writes the project's own farm geometry into scenarios/assets/ (or DIR): a floating collar
# ring and a feed barge (binary STL) and a cage site's seabed as an OctoMap (site_map.bt),
# with build/auvplan-make-assets (assets/FarmMeshes.cpp says what each is).
#
#   scripts/make-farm-assets.sh [DIR]      (BUILD_DIR, default build)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
DIR=${1:-$ROOT/scenarios/assets}
mkdir -p "$DIR"
if [[ ! -x "$BUILD_DIR/auvplan-make-assets" ]]; then
  cmake --build "$BUILD_DIR" --target auvplan-make-assets
fi
"$BUILD_DIR/auvplan-make-assets" "$DIR"
