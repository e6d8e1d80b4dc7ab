#!/usr/bin/env bash
# Cutaway quick start for a fresh Debian 12 machine.
#   scripts/quickstart.sh run   install what is missing, build the release preset, run the demo:
#                               replay examples/ into ./out/, then open Cutaway Studio on a demo
#                               document when a display is present
#   scripts/quickstart.sh test  install what is missing, build the release preset, run every test
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-run}"
case "$mode" in run|test) ;; *) echo "usage: $0 run|test" >&2; exit 2 ;; esac

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  nlohmann-json3-dev libcli11-dev libstb-dev libtinyobjloader-dev libtinygltf-dev
  libepoxy-dev libegl-dev libegl1 libegl-mesa0 libgl1-mesa-dri libgl-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libglfw3-dev libimgui-dev
  zlib1g-dev libopenvdb-dev
  xvfb xauth xdotool x11-apps
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -eq 0 ]; then
    echo "== installing: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}"
  else
    echo "Cutaway needs these Debian packages; install them with:" >&2
    echo "  sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
    exit 1
  fi
fi

echo "== building (release preset)"
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"

if [ "$mode" = run ]; then
  echo "== replaying the documents in examples/ into ./out/"
  build/release/bin/cutaway run examples/*.json --out out --export glb,obj,ply,stl,png
  echo "Renders and exports are in $(pwd)/out/ (open the .png files, or the .glb in any glTF viewer)."
  if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
    echo "== opening Cutaway Studio on examples/owada2003-fig4-loop-extrusion.json (F1 lists the shortcuts)"
    exec build/release/bin/cutaway-studio examples/owada2003-fig4-loop-extrusion.json
  else
    echo "No display: Cutaway Studio not opened (run build/release/bin/cutaway-studio on a desktop)."
  fi
else
  echo "== running every test (release)"
  ctest --preset release -j "$(nproc)"
  echo "== building and running the tests again under AddressSanitizer + UBSan (debug preset; the Studio window test runs in release only)"
  cmake --preset debug >/dev/null
  cmake --build --preset debug -j "$(nproc)"
  ctest --preset debug -j "$(nproc)"
fi
