#!/usr/bin/env python3
"""Writes assets/makehuman/binding.toml: the paper's marker layout on the MakeHuman head.

Usage: tools/makehuman_binding.py ../shared/data/makehuman/base.obj assets/makehuman/binding.toml

Each marker is aimed at in the frontal plane (x, y relative to the mouth, in mm, the same
anatomical aims the default head uses, docs/head-model.md) and placed where a ray along -z
first meets the head region of group "body" (faces whose corners all lie above y = 6.0 dm),
so every stated position lies on the mesh surface. Positions are in the mesh's own units
(decimetres) and frame (x to the subject's left, y up, z forward). Plain Python, no packages.
"""
import sys

AIMS = [  # name, x mm, y mm above the mouth line, note
    ("lip_upper", 0.0, 4.5, "upper lip, midline, on the vermilion"),
    ("lip_lower", 0.0, -6.0, "lower lip, midline, on the vermilion"),
    ("lip_corner", None, None, "left mouth corner (commissure)"),
    ("lip_upper_side", 11.0, 3.5, "upper lip, halfway to the left corner"),
    ("lip_lower_side", 10.0, -5.0, "lower lip, halfway to the left corner"),
    # Cheeks and forehead as the corpus layout defines them (docs/corpus-model.md), as
    # offsets from the mouth: the same aims the default head uses.
    ("cheek_1", 36.0, 14.0, "beside the nose wing, top of the nasolabial fold"),
    ("cheek_2", 38.0, -4.0, "lateral to the left mouth corner"),
    ("cheek_3", 28.0, -22.0, "chin, beside the mentolabial sulcus"),
    ("cheek_4", 52.0, 10.0, "mid cheek"),
    ("cheek_5", 50.0, -16.0, "lower cheek over the mandible"),
    ("cheek_6", 55.0, 34.0, "over the cheekbone"),
    ("cheek_7", 46.0, -8.0, "over the masseter, towards the jaw angle (this face is narrower there)"),
    ("forehead_1", 18.0, 102.0, "forehead, above the left brow, inner"),
    ("forehead_2", 45.0, 97.0, "forehead, above the left brow, outer"),
    ("head_1", 0.0, 132.0, "forehead top, midline (rigid)"),
    ("head_2", 62.0, 84.0, "left temple (rigid)"),
    ("head_3", -62.0, 84.0, "right temple (rigid)"),
    ("head_4", 0.0, 72.0, "nose bridge between the eyes (nasion, rigid)"),
]


def read_head(path):
    vs, faces, group = [], [], None
    for line in open(path):
        if line.startswith("v "):
            vs.append(tuple(float(t) for t in line.split()[1:4]))
        elif line.startswith("g "):
            group = line.split()[1]
        elif line.startswith("f ") and group == "body":
            idx = [int(t.split("/")[0]) - 1 for t in line.split()[1:]]
            if all(vs[i][1] > 6.0 for i in idx):
                faces.append(idx)
    return vs, faces


def ray_down_z(vs, faces, x, y):
    """Front-most point of the mesh on the line (x, y, *), triangles fanned from corner 0."""
    best = None
    for f in faces:
        for t in range(len(f) - 2):
            a, b, c = vs[f[0]], vs[f[t + 1]], vs[f[t + 2]]
            det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
            if abs(det) < 1e-14:
                continue
            u = ((x - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (y - a[1])) / det
            v = ((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / det
            if u < 0 or v < 0 or u + v > 1:
                continue
            z = a[2] + u * (b[2] - a[2]) + v * (c[2] - a[2])
            if best is None or z > best:
                best = z
    return best


def main():
    vs, faces = read_head(sys.argv[1])
    used = sorted({i for f in faces for i in f})
    # The mouth line: the midline's most recessed point between the lips, below the nose tip.
    tip = max(used, key=lambda i: vs[i][2])
    mid = [i for i in used if abs(vs[i][0]) < 1e-6 and vs[tip][1] - 0.6 < vs[i][1] < vs[tip][1] - 0.15
           and vs[i][2] > vs[tip][2] - 0.3]
    lips = sorted(mid, key=lambda i: vs[i][1])
    # Front-most profile samples between chin and nose; the mouth is the deepest notch.
    samples = []
    y = vs[tip][1] - 0.5
    while y < vs[tip][1] - 0.15:
        z = ray_down_z(vs, faces, 0.0, y)
        if z is not None:
            samples.append((z, y))
        y += 0.002
    # The notch between the two lip maxima.
    upper = max((s for s in samples if s[1] > vs[tip][1] - 0.3), key=lambda s: s[0])
    lower = max((s for s in samples if s[1] < upper[1] - 0.05), key=lambda s: s[0])
    between = [s for s in samples if lower[1] < s[1] < upper[1]]
    mouth_y = min(between, key=lambda s: s[0])[1]
    mouth_line_y = mouth_y
    # The left corner: walking left along the mouth line, the last place where the profile
    # still has a notch (at least 0.3 mm deep) between the lips.
    corner_p, x = None, 0.0
    while x < 0.4:
        profile = []
        for k in range(-40, 41):
            yy = mouth_y + k * 0.0025
            z = ray_down_z(vs, faces, x, yy)
            if z is not None:
                profile.append((yy, z))
        deepest = min((q for q in profile if abs(q[0] - mouth_y) < 0.03), key=lambda q: q[1])
        above = max(q[1] for q in profile if q[0] > deepest[0])
        below = max(q[1] for q in profile if q[0] < deepest[0])
        if min(above, below) - deepest[1] < 0.003:
            break
        corner_p = (x, deepest[0], deepest[1])
        mouth_y = deepest[0]
        x += 0.005
    out = []
    for name, x, y, note in AIMS:
        if x is None:
            p = corner_p
        else:
            px, py = x / 100.0, mouth_line_y + y / 100.0
            pz = ray_down_z(vs, faces, px, py)
            if pz is None:
                sys.exit("no surface at " + name)
            p = (px, py, pz)
        out.append((name, p, note))
    lines = [
        "# Marker binding of the MakeHuman hm08 base mesh (../shared/data/makehuman/base.obj, CC0),",
        "# written by tools/makehuman_binding.py. Units: the mesh's own (decimetres), its own frame",
        "# (x to the subject's left, y up, z forward). Positions lie on the head region of group",
        "# body (faces above y = 6.0 dm); face markers on the subject's left half (+x), mirrored",
        "# to the right by symmetry. Mouth line found at y = %.4f dm, mouth width %.1f mm."
        % (mouth_line_y, 200.0 * corner_p[0]),
        'format = "speechface-binding"',
        "version = 1",
        'units = "dm"',
        'side = "left"',
        'snap_groups = ["body"]',
    ]
    for name, p, note in out:
        lines += ["", "[markers.%s]" % name, "# " + note,
                  "position = [%s]" % ", ".join("%.5f" % c for c in p)]
    with open(sys.argv[2], "w") as f:
        f.write("\n".join(lines) + "\n")


main()
