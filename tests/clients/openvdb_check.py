# OpenVDB's own Python module (python3-openvdb) reads Cutaway's .vdb: a level set per region
# with the label map's voxel size, inside where the label map says so, and a color grid active
# exactly on the labelled voxels.
import os
import sys

import numpy
import pyopenvdb as vdb

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from client_check import check, finish, read_nrrd  # noqa: E402

work = sys.argv[1]


for doc in ("organ-cut", "owada2008-fig1c-e-peach-painted"):
    _, keys, labels, spacing = read_nrrd(os.path.join(work, doc + ".seg.nrrd"))
    h = spacing[0]
    grids = {g.name: g for g in vdb.readAll(os.path.join(work, doc + ".vdb"))[0]}
    names = {keys[k]: int(keys[k.replace("_Name", "_LabelValue")]) for k in keys if k.endswith("_Name")}
    check(set(grids) == set(names) | {"color"}, f"{doc}: grids {sorted(grids)}")
    for name, value in names.items():
        g = grids.get(name)
        if g is None:
            continue
        check(g.gridClass == vdb.GridClass.LEVEL_SET, f"{doc}: '{name}' is a level set")
        check(abs(g.transform.voxelSize()[0] - h) < 1e-9 * h, f"{doc}: '{name}' voxel size {g.transform.voxelSize()[0]} is the label map's {h}")
        check(g.activeVoxelCount() > 0, f"{doc}: '{name}' has {g.activeVoxelCount()} active voxels")
        dense = numpy.zeros(labels.shape[::-1], dtype=numpy.float32)  # x, y, z
        g.copyToArray(dense, ijk=(0, 0, 0))
        inside = dense.transpose(2, 1, 0) < 0
        mine = labels == value
        check(bool(inside[mine].all()), f"{doc}: '{name}' is inside (negative) on all {int(mine.sum())} of its label's voxels")
    color = grids.get("color")
    if color is not None:
        check(color.activeVoxelCount() == int((labels > 0).sum()), f"{doc}: color active on {color.activeVoxelCount()} voxels, {int((labels > 0).sum())} labelled")

finish("openvdb")
