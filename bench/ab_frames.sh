#!/usr/bin/env bash
# Two builds timed alternately on the #10 commands (zbuffer --shading gouraud, 1280x720, 2
# threads): on a noisy machine only such back-to-back pairs give a ratio worth reading.
#
#     OLD=/path/to/old/sightline bench/ab_frames.sh [PAIRS] [SCENES]   (default 3 "bunny soup")
#
# NEW defaults to build/cli/sightline. Each line: the frame median and the stage medians (ms) of
# one run; the bunny with --aov rgba,z (the planes llvmpipe writes), the 1M soup with every AOV.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
old=${OLD:?set OLD to the sightline binary to compare with}
new=${NEW:-$root/build/cli/sightline}
pairs=${1:-3}
scenes=${2:-"bunny soup"}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$root"

# One run of binary $1 on scene $2, summarised.
run() {
    local args=(--methods zbuffer --shading gouraud --sizes 1280x720 --threads 2 --static)
    if [ "$2" = bunny ]; then
        "$1" bench scenes/bunny.json "${args[@]}" --frames 20 --warmup 2 --aov rgba,z \
            --json "$tmp/run.json" > /dev/null 2>&1
    else
        "$1" bench gen:triangles:1000000 "${args[@]}" --frames 6 --warmup 1 \
            --json "$tmp/run.json" > /dev/null 2>&1
    fi
    jq -r '.results[0] | "\(.median_ms * 100 | round / 100) ms  " +
        (.stages_ms | to_entries | map("\(.key) \(.value * 100 | round / 100)") | join(" "))' \
        "$tmp/run.json"
}

for i in $(seq "$pairs"); do
    for scene in $scenes; do
        echo "$scene pair $i old: $(run "$old" "$scene")"
        echo "$scene pair $i new: $(run "$new" "$scene")"
    done
done
