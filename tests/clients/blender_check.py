# Blender (Debian's 3.4) imports Cutaway's exports: run by run_client.sh as
#   blender -b --factory-startup --python-exit-code 1 --python blender_check.py -- WORK_DIR
import json
import os
import sys

import bpy
import numpy

# Blender 3.4's glTF importer calls numpy.bool, which numpy 1.24 removed (README: Blender).
if not hasattr(numpy, "bool"):
    numpy.bool = bool

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from client_check import check, finish  # noqa: E402

work = sys.argv[sys.argv.index("--") + 1]


def shown_regions(doc):
    info = json.load(open(os.path.join(work, doc + ".info.json")))
    return {r["name"]: r["surface"]["triangles"] for r in info["regions"] if r["visible"] and not r["deactivated"] and "surface" in r}


def meshes():
    return {o.name: o for o in bpy.context.scene.objects if o.type == "MESH"}


for doc, textured in (("organ-cut", True), ("owada2008-fig1c-e-peach-painted", False)):
    regions = shown_regions(doc)
    for kind in ("glb", "obj"):
        bpy.ops.wm.read_factory_settings(use_empty=True)
        path = os.path.join(work, doc + "." + kind)
        if kind == "glb":
            bpy.ops.import_scene.gltf(filepath=path)
        else:
            bpy.ops.wm.obj_import(filepath=path)
        found = meshes()
        particles = {n: o for n, o in found.items() if n.endswith("-particles")}
        found = {n: o for n, o in found.items() if n not in particles}
        check(set(found) == set(regions), f"{doc}.{kind}: objects {sorted(found)} are the regions {sorted(regions)}")
        if kind == "glb" and doc.endswith("painted"):
            # The painted particles come as point clouds with their colors.
            check(len(particles) >= 1, f"{doc}.glb: particle point clouds {sorted(particles)}")
            for name, o in particles.items():
                check(len(o.data.vertices) > 10 and len(o.data.polygons) == 0, f"{doc}.glb: '{name}' has {len(o.data.vertices)} points")
                check(len(o.data.color_attributes) >= 1 or len(o.data.attributes) > 1, f"{doc}.glb: '{name}' carries colors")
        for name, triangles in regions.items():
            if name in found:
                n = len(found[name].data.polygons)
                check(n == triangles, f"{doc}.{kind}: '{name}' has {n} triangles, Cutaway reports {triangles}")
                check(len(found[name].data.materials) >= 1, f"{doc}.{kind}: '{name}' has materials {[m.name for m in found[name].data.materials]}")
        images = [i for i in bpy.data.images if i.size[0] > 0]
        if textured:
            check(len(images) >= 1, f"{doc}.{kind}: the cap texture is an image in Blender ({[i.name for i in images]})")
    # The PLY: every shown region in one mesh with vertex colors; the particles as points.
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_mesh.ply(filepath=os.path.join(work, doc + ".ply"))
    found = list(meshes().values())
    check(len(found) == 1 and len(found[0].data.polygons) == sum(regions.values()),
          f"{doc}.ply: one mesh of {sum(regions.values())} triangles ({[len(o.data.polygons) for o in found]})")
    if found:
        check(len(found[0].data.vertex_colors) + len(found[0].data.color_attributes) >= 1, f"{doc}.ply: vertex colors")
    if doc.endswith("painted"):
        bpy.ops.wm.read_factory_settings(use_empty=True)
        bpy.ops.import_mesh.ply(filepath=os.path.join(work, doc + ".particles.ply"))
        found = list(meshes().values())
        check(len(found) == 1 and len(found[0].data.vertices) > 100 and len(found[0].data.polygons) == 0,
              f"{doc}.particles.ply: one point cloud ({[len(o.data.vertices) for o in found]} points)")
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.object.volume_import(filepath=os.path.join(work, doc + ".vdb"))
    volumes = [o for o in bpy.context.scene.objects if o.type == "VOLUME"]
    check(len(volumes) == 1, f"{doc}.vdb: one volume object")
    if volumes:
        volumes[0].data.grids.load()
        grids = {g.name: g.data_type for g in volumes[0].data.grids}
        check(all(grids.get(r) == "FLOAT" for r in regions), f"{doc}.vdb: a float grid per region ({grids})")
        check(grids.get("color") == "VECTOR_FLOAT", f"{doc}.vdb: the color grid")

finish("blender")
