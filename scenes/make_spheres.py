#!/usr/bin/python3
"""Generate a sightline-scene/1 file: a cloud of N random spheres above a checker floor.

The spheres fill a ball floating above the floor plane; the ball's radius grows with the cube
root of N so the density (and so the look) stays the same for any count, and the camera backs off
to keep the whole cloud in view. Radii, positions and materials come from Python's Mersenne
Twister seeded with --seed, using only random.random(), so the same seed gives the same file on
every Python 3 version and platform.

    scenes/make_spheres.py --count 10000 --seed 1 -o scenes/spheres-10k.json

Output is compact JSON: one sphere per line, numbers rounded to 4 decimals.
"""

import argparse
import math
import random
import sys

# name -> (material, weight). Mostly diffuse and diffuse+specular; a few mirrors.
MATERIALS = [
    ("red",    {"color": [0.85, 0.18, 0.15], "ka": 0.1, "kd": 0.8, "ks": 0.1, "shininess": 20}, 16),
    ("green",  {"color": [0.2, 0.7, 0.25], "ka": 0.1, "kd": 0.8, "ks": 0.1, "shininess": 20}, 16),
    ("blue",   {"color": [0.2, 0.35, 0.9], "ka": 0.1, "kd": 0.8, "ks": 0.1, "shininess": 20}, 16),
    ("ivory",  {"color": [0.9, 0.88, 0.8], "ka": 0.1, "kd": 0.8, "ks": 0.1, "shininess": 20}, 12),
    ("gloss_yellow", {"color": [0.95, 0.8, 0.2], "ka": 0.1, "kd": 0.7, "ks": 0.6,
                      "shininess": 80}, 14),
    ("gloss_violet", {"color": [0.6, 0.25, 0.85], "ka": 0.1, "kd": 0.7, "ks": 0.6,
                      "shininess": 80}, 14),
    ("gloss_teal",   {"color": [0.15, 0.7, 0.75], "ka": 0.1, "kd": 0.7, "ks": 0.6,
                      "shininess": 80}, 9),
    ("chrome", {"color": [0.9, 0.9, 0.9], "ka": 0.02, "kd": 0.1, "ks": 0.8, "shininess": 200,
                "reflect": 0.8}, 2),
    ("gold",   {"color": [1.0, 0.78, 0.34], "ka": 0.05, "kd": 0.3, "ks": 0.8, "shininess": 150,
                "reflect": 0.6}, 1),
]

FLOOR = {"pattern": {"type": "checker", "colors": [[0.85, 0.85, 0.85], [0.15, 0.15, 0.15]],
                     "size": 1}, "ka": 0.1, "kd": 0.8, "reflect": 0.1}

DENSITY_RADIUS = 3.5   # cloud radius for 10,000 spheres
R_MIN, R_MAX = 0.05, 0.2


def num(x):
    """A number rounded to 4 decimals, written as short as possible ("1", "0.25", "-3.1416")."""
    s = "%.4f" % x
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def vec(v):
    return "[" + ", ".join(num(x) for x in v) + "]"


def obj(d):
    """Compact one-line JSON for a dict of strings, numbers, lists and nested dicts."""
    parts = []
    for k, v in d.items():
        if isinstance(v, str):
            val = '"%s"' % v
        elif isinstance(v, dict):
            val = obj(v)
        elif isinstance(v, list):
            val = "[" + ", ".join(vec(x) if isinstance(x, list) else num(x) for x in v) + "]"
        else:
            val = num(v)
        parts.append('"%s": %s' % (k, val))
    return "{ " + ", ".join(parts) + " }"


def generate(count, seed):
    rng = random.Random(seed)
    cloud_r = max(1.0, DENSITY_RADIUS * (count / 10000.0) ** (1.0 / 3.0))
    centre = (0.0, cloud_r + 0.8, 0.0)
    total = sum(w for _, _, w in MATERIALS)

    def pick_material():
        u = rng.random() * total
        for name, _, w in MATERIALS:
            if u < w:
                return name
            u -= w
        return MATERIALS[-1][0]

    spheres = []
    for _ in range(count):
        while True:  # uniform in the unit ball by rejection
            p = [2.0 * rng.random() - 1.0 for _ in range(3)]
            if p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= 1.0:
                break
        radius = R_MIN + (R_MAX - R_MIN) * rng.random() ** 2
        c = [centre[i] + cloud_r * p[i] for i in range(3)]
        spheres.append((c, radius, pick_material()))

    dist = cloud_r * 3.6
    eye = [0.35 * dist, centre[1] + 0.45 * dist, -dist]
    look_at = [0.0, centre[1] - 0.15 * cloud_r, 0.0]
    lights = [
        {"type": "point", "position": [-2.5 * cloud_r, centre[1] + 3.5 * cloud_r, -2.5 * cloud_r],
         "color": [0.8, 0.8, 0.8]},
        {"type": "point", "position": [3.0 * cloud_r, centre[1] + 1.5 * cloud_r, -2.0 * cloud_r],
         "color": [0.45, 0.45, 0.5]},
    ]

    out = []
    w = out.append
    w("{\n")
    w('  "format": "sightline-scene/1",\n')
    w('  "image": { "width": 640, "height": 480 },\n')
    w('  "camera": { "eye": %s, "look_at": %s, "up": [0, 1, 0], "fov_y": 40 },\n'
      % (vec(eye), vec(look_at)))
    w('  "background": [0.1, 0.13, 0.22],\n')
    w('  "ambient": [1, 1, 1],\n')
    w('  "max_depth": 2,\n')
    w('  "lights": [\n')
    w(",\n".join("    " + obj(l) for l in lights) + "\n")
    w("  ],\n")
    w('  "materials": {\n')
    mats = [("floor", FLOOR)] + [(n, m) for n, m, _ in MATERIALS]
    w(",\n".join('    "%s": %s' % (n, obj(m)) for n, m in mats) + "\n")
    w("  },\n")
    w('  "objects": [\n')
    lines = ['    { "type": "plane", "name": "floor", "normal": [0, 1, 0], "offset": 0, '
             '"material": "floor" }']
    for c, r, m in spheres:
        lines.append('    { "type": "sphere", "center": %s, "radius": %s, "material": "%s" }'
                     % (vec(c), num(r), m))
    w(",\n".join(lines) + "\n")
    w("  ]\n")
    w("}\n")
    return "".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=10000, help="number of spheres (default 10000)")
    ap.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    ap.add_argument("-o", "--output", metavar="FILE", help="write here instead of stdout")
    args = ap.parse_args()
    if args.count < 0:
        ap.error("--count must be >= 0")
    text = generate(args.count, args.seed)
    if args.output:
        with open(args.output, "w", encoding="utf-8") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
