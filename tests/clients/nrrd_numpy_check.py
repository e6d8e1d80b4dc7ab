# A NumPy script reads Cutaway's label map (.seg.nrrd) and colors (.rgba.nrrd) without any
# NRRD library, as a user's own analysis would, and checks each label's voxels against the
# region's volume from `cutaway info` (within half a voxel layer of its surface).
import json
import os
import sys

import numpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from client_check import check, finish, read_nrrd  # noqa: E402

work = sys.argv[1]


for doc in ("organ-cut", "owada2008-fig1c-e-peach-painted"):
    info = json.load(open(os.path.join(work, doc + ".info.json")))
    regions = {r["name"]: r["surface"] for r in info["regions"] if r["visible"] and not r["deactivated"] and "surface" in r}
    fields, keys, labels, spacing = read_nrrd(os.path.join(work, doc + ".seg.nrrd"))
    check(fields["space"] == "left-posterior-superior", f"{doc}: LPS space")
    h = spacing[0]
    check(numpy.allclose(spacing, h), f"{doc}: isotropic voxels {spacing}")
    names = {int(keys[f"Segment{i}_LabelValue"]): keys[f"Segment{i}_Name"] for i in range(len(regions)) if f"Segment{i}_Name" in keys}
    check(set(names.values()) == set(regions), f"{doc}: segments {sorted(names.values())} are the regions")
    for value, name in names.items():
        count = int((labels == value).sum())
        volume, area = regions[name]["volume"], regions[name]["area"]
        check(abs(count * h**3 - volume) <= 0.5 * area * h,
              f"{doc}: '{name}' {count} voxels = {count * h**3:.4f}, its volume {volume:.4f} (within half a voxel layer, {0.5 * area * h:.4f})")
    _, _, colors, _ = read_nrrd(os.path.join(work, doc + ".rgba.nrrd"))
    alpha = colors.reshape(labels.shape + (4,))[..., 3]
    check(((alpha > 0) == (labels > 0)).all(), f"{doc}: colored voxels are the labelled ones")

finish("numpy")
