#!/usr/bin/env python3
"""The lip-sync cost of recognition (issue 14): mean per-marker distance (mm) between two
animations of the same speech, e.g. from audio alone and from the script.

Usage: lipsync_cost.py FACE_JSON ANIM_A ANIM_B
The ANIMs (`speechface animate --out X.json`) hold the face model's PCA weights per frame;
markers are rebuilt as base + sum_k w_k component_k (the model's units, mm), and the mean
over frames and markers of the 3-D distance is printed, with the lip markers' alone.
"""
import json
import math
import sys

model = json.load(open(sys.argv[1]))
a = json.load(open(sys.argv[2]))["frames"]
b = json.load(open(sys.argv[3]))["frames"]
components = model["pca"]["components"]
names = model["markers"]
if len(a) != len(b):
    sys.exit(f"{sys.argv[2]} has {len(a)} frames, {sys.argv[3]} {len(b)}")
total, lips, frames = 0.0, 0.0, 0
lip_markers = [i for i, n in enumerate(names) if n.startswith("lip_")]
for fa, fb in zip(a, b):
    delta = [x - y for x, y in zip(fa["weights"], fb["weights"])]
    per_marker = []
    for m in range(len(names)):
        d = [sum(delta[k] * components[k][3 * m + c] for k in range(len(delta))) for c in range(3)]
        per_marker.append(math.sqrt(sum(x * x for x in d)))
    total += sum(per_marker) / len(per_marker)
    lips += sum(per_marker[i] for i in lip_markers) / len(lip_markers)
    frames += 1
print(f"{total / frames:.3f} {lips / frames:.3f}")
