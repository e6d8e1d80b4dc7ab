#!/usr/bin/env bash
# Real clients open what Cutaway exports (ctest label "clients", not in the default run):
#   run_client.sh blender|openvdb|numpy CUTAWAY SOURCE_DIR WORK_DIR
# Exports a cut organ (textured caps) and the painted peach of owada2008 Figure 1 with
# `cutaway run --export glb,obj,vdb,nrrd` (and ply,particles for Blender), then has the client read them and check what it
# finds against Cutaway's own report. Exits 77 (ctest: skipped) with a message when the client
# is not installed.
set -euo pipefail
client="$1" cutaway="$2" src="$3" work="$4"
python=/usr/bin/python3  # Debian's, where python3-numpy and python3-openvdb install
skip() { echo "SKIPPED: $1"; exit 77; }
case "$client" in
  blender) command -v blender >/dev/null || skip "blender is not installed (apt-get install blender)" ;;
  openvdb) "$python" -c "import pyopenvdb" 2>/dev/null || skip "python3-openvdb is not installed (apt-get install python3-openvdb)"
           "$cutaway" run --help | grep -q vdb || true ;;
  numpy)   "$python" -c "import numpy" 2>/dev/null || skip "python3-numpy is not installed (apt-get install python3-numpy)" ;;
  *) echo "unknown client '$client'" >&2; exit 2 ;;
esac
rm -rf "$work" && mkdir -p "$work"
formats=glb,obj,nrrd
if [ "$client" != numpy ]; then formats=$formats,vdb; fi
if [ "$client" = blender ]; then formats=$formats,ply; fi
"$cutaway" run "$src/examples/organ-cut.json" "$src/examples/owada2008-fig1c-e-peach-painted.json" \
  --export "$formats" --volume-resolution 128 --out "$work" --json > "$work/run.json" ||
  { [ $? -eq 2 ] && grep -q OpenVDB "$work/run.json" && skip "this cutaway was built without OpenVDB"; exit 1; }
if [ "$client" = blender ]; then
  "$cutaway" run "$src/examples/owada2008-fig1c-e-peach-painted.json" --export particles --out "$work" > /dev/null
fi
for doc in organ-cut owada2008-fig1c-e-peach-painted; do
  "$cutaway" info --json "$src/examples/$doc.json" > "$work/$doc.info.json"
done
case "$client" in
  blender) blender -b --factory-startup --python-exit-code 1 --python "$src/tests/clients/blender_check.py" -- "$work" ;;
  openvdb) "$python" "$src/tests/clients/openvdb_check.py" "$work" ;;
  numpy)   "$python" "$src/tests/clients/nrrd_numpy_check.py" "$work" ;;
esac
