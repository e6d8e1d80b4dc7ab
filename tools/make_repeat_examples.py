#!/usr/bin/env python3
"""Writes the copy-paste examples: examples/data/fence-boards.ply and fence-slats.ply (two
fences with the same pitch, 1.0, and other pickets), fence-bent.ply (the boards bent along an
arc, to straighten) and the documents examples/copy-paste-fig6-fence-along-a-path.json,
copy-paste-fig9-one-handle-set-two-fences.json, copy-paste-fig2-straighten.json and
copy-paste-fig1-overview.json.
Run from the repository root: python3 tools/make_repeat_examples.py"""

import json
import math
import os


def box(v, f, lo, hi):
    b = len(v)
    for i in range(8):
        v.append([(hi if i & 1 else lo)[0], (hi if i & 2 else lo)[1], (hi if i & 4 else lo)[2]])
    for q in [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]:
        f.append([b + q[0], b + q[1], b + q[2]])
        f.append([b + q[0], b + q[2], b + q[3]])


def fence(pickets, width, height, top):
    """Pickets j at x in [j, j + width], two rails behind, a post 2.6 high at each end."""
    v, f = [], []
    for j in range(pickets):
        box(v, f, (j, 0, 0), (j + width, height, 0.12))
        if top:  # a pointed cap: a thin box above, narrower
            box(v, f, (j + 0.3 * width, height, 0.02), (j + 0.7 * width, height + 0.15, 0.1))
    x0, x1 = -0.5, pickets - 1 + width + 0.5
    for y in (0.6, 1.6):
        box(v, f, (x0, y, -0.1), (x1, y + 0.15, 0))
    box(v, f, (x0 - 0.2, 0, -0.15), (x0, 2.6, 0.15))  # posts of one height: both fences scale alike
    box(v, f, (x1, 0, -0.15), (x1 + 0.2, 2.6, 0.15))
    return v, f


def bent_fence(radius):
    """The 7-board fence with its rails in boxes 0.25 long (so they bend), bent in its plane
    along an arc of `radius`: the line y = 1 (half the boards' height) becomes the arc, x its arc
    length from the middle, y - 1 the distance outward from the arc's center below."""
    v, f = [], []
    width, height, pickets = 0.55, 2.0, 7
    for j in range(pickets):
        box(v, f, (j, 0, 0), (j + width, height, 0.12))
    x0, x1 = -0.5, pickets - 1 + width + 0.5
    n = int(round((x1 - x0) / 0.25))
    for y in (0.6, 1.6):
        for i in range(n):
            box(v, f, (x0 + (x1 - x0) * i / n, y, -0.1), (x0 + (x1 - x0) * (i + 1) / n, y + 0.15, 0))
    box(v, f, (x0 - 0.2, 0, -0.15), (x0, 2.6, 0.15))
    box(v, f, (x1, 0, -0.15), (x1 + 0.2, 2.6, 0.15))
    return [bend(p, radius) for p in v], f


FIG2_MID, FIG2_AXIS_Y = 0.5 * (6 + 0.55), 1.0


def bend(p, radius):
    u, w = p[0] - FIG2_MID, p[1] - FIG2_AXIS_Y
    a = u / radius
    return [round(FIG2_MID + (radius + w) * math.sin(a), 6), round(FIG2_AXIS_Y - radius + (radius + w) * math.cos(a), 6), p[2]]


def save_ply(path, v, f):
    with open(path, "w") as o:
        o.write("ply\nformat ascii 1.0\ncomment a fence for the copy-paste examples (tools/make_repeat_examples.py)\n")
        o.write("element vertex %d\nproperty float x\nproperty float y\nproperty float z\n" % len(v))
        o.write("element face %d\nproperty list uchar int vertex_indices\nend_header\n" % len(f))
        for p in v:
            o.write("%g %g %g\n" % tuple(p))
        for t in f:
            o.write("3 %d %d %d\n" % tuple(t))


class Camera:
    def __init__(self, eye, target, width=960, height=640, fov=35.0):
        self.eye, self.target, self.w, self.h, self.fov = eye, target, width, height, fov

    def to_json(self):
        return {"projection": "perspective", "eye": self.eye, "target": self.target, "up": [0, 1, 0],
                "fov_y_deg": self.fov, "width": self.w, "height": self.h}

    def project(self, p):
        sub = lambda a, b: [a[i] - b[i] for i in range(3)]
        dot = lambda a, b: sum(a[i] * b[i] for i in range(3))
        cross = lambda a, b: [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
        norm = lambda a: [x / math.sqrt(dot(a, a)) for x in a]
        fwd = norm(sub(self.target, self.eye))
        right = norm(cross(fwd, [0, 1, 0]))
        up = cross(right, fwd)
        d = sub(p, self.eye)
        x, y, z = dot(d, right), dot(d, up), dot(d, fwd)
        t = math.tan(math.radians(self.fov) / 2)
        aspect = self.w / self.h
        return [round((x / (z * t * aspect) + 1) / 2 * self.w, 2), round((1 - y / (z * t)) / 2 * self.h, 2)]


def handles(path, height):
    return {"format": "cutaway-repeat-handles", "version": 1, "up": [0, 1, 0],
            "path": [[round(c, 6) for c in p] for p in path],
            "vertical": [[round(c, 6) for c in path[0]], [round(path[0][0], 6), round(height, 6), round(path[0][2], 6)]]}


def paste_op(region, cam, a, b, h, name, color):
    stroke = [cam.project([a[0] + (b[0] - a[0]) * i / 30, a[1] + 0.03 * math.sin(i), a[2]]) for i in range(31)]
    return {"op": "repeat_paste", "camera": cam.to_json(), "strokes": [{"points": stroke}],
            "params": {"region": region, "handles": h, "name": name, "color": color}}


def main():
    os.makedirs("examples/data", exist_ok=True)
    save_ply("examples/data/fence-boards.ply", *fence(7, 0.55, 2.0, False))
    save_ply("examples/data/fence-slats.ply", *fence(9, 0.3, 2.2, True))
    cam = Camera([3.5, 3.0, 13.0], [3.5, 1.1, 0.0])
    view = Camera([4.5, 11.0, 23.0], [4.5, 0.0, 3.5]).to_json()
    # Figure 6: the path winds over the ground in front, the vertical handle 1.4 times the fence.
    path = [[-2 + 0.5 * i, 0.0, 5 + 1.6 * math.sin(0.35 * i)] for i in range(26)]
    h = handles(path, 2.8)
    doc = {"format": "cutaway-document", "version": 1,
           "metadata": {"title": "Copy-paste Figure 6: a fence pasted along a path",
                        "description": "A 7-board fence (examples/data/fence-boards.ply) is stroked along its boards: 7 elements of 1.0 are found. "
                                       "The handles: a path winding 12.5 over the ground in front and a vertical stroke 1.4 times the fence's height. "
                                       "The copy holds as many whole boards as fit the path at that scale (14), bent along it.",
                        "expected_repetitions": [14]},
           "view": view,
           "operations": [{"op": "import_mesh", "params": {"path": "data/fence-boards.ply", "name": "fence", "color": [0.62, 0.45, 0.3]}},
                          paste_op("fence", cam, [0, 1.0, 0], [6.55, 1.0, 0], h, "fence-along-the-path", [0.72, 0.52, 0.33])]}
    json.dump(doc, open("examples/copy-paste-fig6-fence-along-a-path.json", "w"), indent=1)
    # Figure 9: one handle set, two sources of the same pitch.
    path9 = [[8 * math.cos(math.radians(200 - 4 * i)), 0.0, 6 + 8 * math.sin(math.radians(200 - 4 * i))] for i in range(36)]
    h9 = handles(path9, 2.4)
    doc9 = {"format": "cutaway-document", "version": 1,
            "metadata": {"title": "Copy-paste Figure 9: one handle set dresses two fences",
                         "description": "Two fences with the same pitch and other boards (fence-boards.ply, fence-slats.ply with pointed caps) "
                                        "are pasted along the same handles: an arc on the ground and a vertical stroke. Both hold the same number of whole elements (the second copy is moved aside to show both).",
                         "expected_repetitions": [20, 20]},
            "view": Camera([4.0, 25.0, 40.0], [4.0, 0.0, 4.0]).to_json(),
            "operations": [{"op": "import_mesh", "params": {"path": "data/fence-boards.ply", "name": "boards", "color": [0.62, 0.45, 0.3]}},
                           {"op": "import_mesh", "params": {"path": "data/fence-slats.ply", "name": "slats", "color": [0.85, 0.85, 0.8]}},
                           {"op": "transform_region", "params": {"region": "slats", "translate": [0, 0, -4]}},
                           paste_op("boards", cam, [0, 1.0, 0], [6.55, 1.0, 0], h9, "boards-on-the-arc", [0.72, 0.52, 0.33]),
                           paste_op("slats", cam, [0, 1.0, -4], [8.3, 1.0, -4], h9, "slats-on-the-arc", [0.92, 0.92, 0.88]),
                           # shown beside the first (the handles are the same)
                           {"op": "transform_region", "params": {"region": "slats-on-the-arc", "translate": [13, 0, 0]}}]}
    json.dump(doc9, open("examples/copy-paste-fig9-one-handle-set-two-fences.json", "w"), indent=1)
    # Figure 2: a bent fence straightened by a stroke along its middle (seen face on, orthographic),
    # then stroked along its boards and pasted along the Figure 6 path; the bent one stays behind.
    radius = 5.0
    save_ply("examples/data/fence-bent.ply", *bent_fence(radius))
    ortho = {"projection": "orthographic", "eye": [FIG2_MID, 0.7, 20.0], "target": [FIG2_MID, 0.7, 0.0], "up": [0, 1, 0],
             "ortho_height": 6.0, "near": 0.1, "far": 100.0, "width": 1280, "height": 768}
    ppu = 768 / 6.0  # pixels per unit

    def ortho_pixel(p):
        return [round(640 + (p[0] - FIG2_MID) * ppu, 2), round(384 - (p[1] - 0.7) * ppu, 2)]

    axis = [bend([-0.5 + (7.55 - (-0.5)) * i / 40, FIG2_AXIS_Y + 0.02 * math.sin(1.7 * i), 0], radius) for i in range(41)]
    # The straightened fence lies along the stroke's centroid (arc-length weighted): the pickets a pitch
    # apart at that height, the board stroke there.
    seg = [(math.dist(axis[i], axis[i + 1]), [(axis[i][k] + axis[i + 1][k]) / 2 for k in range(2)]) for i in range(40)]
    cy = sum(l * c[1] for l, c in seg) / sum(l for l, c in seg)
    doc2 = {"format": "cutaway-document", "version": 1,
            "metadata": {"title": "Copy-paste Figure 2: a bent fence straightened by one stroke",
                         "description": "A 7-board fence bent along an arc (examples/data/fence-bent.ply; a copy stays behind as it was) is straightened "
                                        "by one stroke along its middle, drawn face on: a 40-pixel mesh over its depth image, the vertices near the stroke "
                                        "pinned on a horizontal line at their arc length, ARAP step 1. Straight again, a stroke along its boards finds "
                                        "its 7 elements and it is pasted along the Figure 6 path.",
                         "expected_repetitions": [14]},
            "view": view,
            "operations": [{"op": "import_mesh", "params": {"path": "data/fence-bent.ply", "name": "bent", "color": [0.55, 0.4, 0.28]}},
                           {"op": "transform_region", "params": {"region": "bent", "translate": [0, 0, -3]}},
                           {"op": "import_mesh", "params": {"path": "data/fence-bent.ply", "name": "fence", "color": [0.62, 0.45, 0.3]}},
                           {"op": "repeat_straighten", "camera": ortho, "strokes": [{"points": [ortho_pixel(p) for p in axis]}],
                            "params": {"region": "fence"}},
                           paste_op("fence", cam, [0, cy, 0], [6.55, cy, 0], h, "straightened-along-the-path", [0.72, 0.52, 0.33])]}
    json.dump(doc2, open("examples/copy-paste-fig2-straighten.json", "w"), indent=1)
    # Figure 1: the overview. One fence, three handle sets: a short straight path (few boards),
    # a long winding one (many), and an arc with a vertical handle twice as tall (bigger boards,
    # so fewer fit): the handles set the shape, the scale and how often the element repeats.
    short = [[1.0 + 0.5 * i, 0.0, 13.0] for i in range(9)]
    winding = [[-2.5 + 0.5 * i, 0.0, 6.5 + 1.6 * math.sin(0.35 * i)] for i in range(26)]
    arc = [[4 + 11 * math.cos(math.radians(235 + 2.5 * i)), 0.0, 2 + 11 * math.sin(math.radians(235 + 2.5 * i))] for i in range(29)]
    doc1 = {"format": "cutaway-document", "version": 1,
            "metadata": {"title": "Copy-paste Figure 1: handles deform the copy and set how often its element repeats",
                         "description": "One 7-board fence (examples/data/fence-boards.ply), stroked along its boards (7 elements of 1.0), pasted three times: "
                                        "along a short straight path at its own height (few boards), along a long winding path 1.4 times as tall (many, bent), "
                                        "and along an arc with a vertical handle twice as tall (bigger boards, so fewer fit the longer path).",
                         "expected_repetitions": [4, 14, 8]},
            "view": Camera([4.0, 15.0, 36.0], [4.0, 0.0, 3.0]).to_json(),
            "operations": [{"op": "import_mesh", "params": {"path": "data/fence-boards.ply", "name": "fence", "color": [0.62, 0.45, 0.3]}},
                           paste_op("fence", cam, [0, 1.0, 0], [6.55, 1.0, 0], handles(short, 2.0), "short-and-straight", [0.72, 0.52, 0.33]),
                           paste_op("fence", cam, [0, 1.0, 0], [6.55, 1.0, 0], handles(winding, 2.8), "long-and-winding", [0.66, 0.5, 0.36]),
                           paste_op("fence", cam, [0, 1.0, 0], [6.55, 1.0, 0], handles(arc, 4.0), "tall-on-an-arc", [0.78, 0.6, 0.4])]}
    json.dump(doc1, open("examples/copy-paste-fig1-overview.json", "w"), indent=1)


if __name__ == "__main__":
    main()
