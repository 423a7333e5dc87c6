#!/usr/bin/env bash
# Image equality between two builds: both binaries render the same EXRs (every polygon method's
# paths and settings, the ray tracer, and a random OBJ soup written here), and every pair must be
# byte-identical. docs/performance.md's "byte-identical" checks come from here.
#
#     OLD=/path/to/old/sightline bench/compare_images.sh [OUT_DIR]     (default out/compare)
#
# NEW defaults to build/cli/sightline. Prints each pair that differs and a summary line; exits 1
# when any pair differs or a render fails.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
old=${OLD:?set OLD to the sightline binary to compare with}
new=${NEW:-$root/build/cli/sightline}
out=${1:-$root/out/compare}
mkdir -p "$out/old" "$out/new"
cd "$root"

# A 60,000-triangle random soup of four triangle sizes, fixed seed, as an OBJ and its scene.
if [ ! -f "$out/soup60k.obj" ]; then
    /usr/bin/python3 - "$out/soup60k.obj" <<'PY'
import random, sys
random.seed(7)
with open(sys.argv[1], "w") as f:
    n = 60000
    for t in range(n):
        cx, cy, cz = random.uniform(-4, 4), random.uniform(0, 4), random.uniform(-4, 4)
        s = random.choice([0.05, 0.1, 0.3, 1.5])
        for k in range(3):
            f.write("v %.6f %.6f %.6f\n" % (cx + random.uniform(-s, s),
                                           cy + random.uniform(-s, s), cz + random.uniform(-s, s)))
    for t in range(n):
        f.write("f %d %d %d\n" % (3 * t + 1, 3 * t + 2, 3 * t + 3))
PY
fi
cat > "$out/soup.json" <<JSON
{ "format": "sightline-scene/1", "image": { "width": 640, "height": 480 },
  "camera": { "eye": [0, 2, -9], "look_at": [0, 2, 0], "up": [0, 1, 0], "fov_y": 50 },
  "background": [0.1, 0.1, 0.2], "ambient": [1, 1, 1],
  "lights": [ { "type": "point", "position": [-5, 8, -6], "color": [0.8, 0.8, 0.8] },
              { "type": "point", "position": [6, 3, -4], "color": [0.3, 0.3, 0.4] } ],
  "materials": { "m": { "color": [0.8, 0.6, 0.4], "ka": 0.1, "kd": 0.7, "ks": 0.4,
                        "shininess": 30 } },
  "objects": [ { "type": "mesh", "name": "soup", "file": "$out/soup60k.obj", "material": "m" } ] }
JSON

count=0
bad=0
# Renders one image (name, render arguments) with both binaries and compares the files.
compare() {
    local name=$1
    shift
    "$old" render "$@" -o "$out/old/$name.exr" > /dev/null 2>&1 || { echo "old failed: $name"; bad=$((bad + 1)); }
    "$new" render "$@" -o "$out/new/$name.exr" > /dev/null 2>&1 || { echo "new failed: $name"; bad=$((bad + 1)); }
    count=$((count + 1))
    if ! cmp -s "$out/old/$name.exr" "$out/new/$name.exr"; then
        echo "DIFFERS: $name ($*)"
        bad=$((bad + 1))
    fi
}

for scene in bunny whitted whitted2 quadrics bodies; do
    for shading in gouraud flat phong; do
        compare "$scene-$shading" "scenes/$scene.json" --method zbuffer --shading "$shading" --aov all --float
    done
    compare "$scene-notes" "scenes/$scene.json" --method zbuffer --zbuffer-path notes --shading gouraud --aov all --float
done
bunny=(scenes/bunny.json --shading gouraud --float)
compare bunny-rgbaz "${bunny[@]}" --method zbuffer --aov rgba,z
compare bunny-t1 "${bunny[@]}" --method zbuffer --aov all --threads 1
compare bunny-tile16 "${bunny[@]}" --method zbuffer --aov all --tile 16
compare bunny-shadows "${bunny[@]}" --method zbuffer --aov all --shadows --shadow-resolution 256
compare bunny-scanline "${bunny[@]}" --method scanline-zbuffer --aov all
compare bunny-span "${bunny[@]}" --method span-scanline --aov all
compare whitted-rt scenes/whitted.json --method raytrace --aov all --float
for shading in gouraud flat phong; do
    compare "soup-$shading" "$out/soup.json" --method zbuffer --shading "$shading" --aov all --float
done
soup=("$out/soup.json" --method zbuffer --shading gouraud --aov all --float)
compare soup-t1 "${soup[@]}" --threads 1
compare soup-tile16 "${soup[@]}" --tile 16
compare soup-notes "${soup[@]}" --zbuffer-path notes
echo "compare_images: $count images, $bad differ or failed"
[ "$bad" -eq 0 ]
