#!/bin/sh
# Memory stays flat over headless runs of every windowed example: the peak resident memory of
# a 240-frame run is within 20 % of a 60-frame run's (a leak per frame would grow it with the
# frame count: 180 frames more, so a leak of 1 MB a frame on a ~700 MB process fails it).
#
#   tests/render/memory.sh [PROFILE_DIR]    # default target/debug (build the examples first:
#                                           # cargo build --features render --examples)
#
# Two machines are imitated: one with Mesa's Vulkan driver (lavapipe, from
# mesa-vulkan-drivers) and one without. kiss3d asks wgpu for every backend and takes Vulkan
# when a Vulkan driver is installed; lavapipe's memory grows with every frame (docs/TESTING.md),
# so the examples call `frf::render::headless::avoid_lavapipe()` and render on GL (llvmpipe)
# there. `vulkan` points the Vulkan loader at lavapipe's ICD (FRF_VK_ICD, default
# /usr/share/vulkan/icd.d/lvp_icd.x86_64.json; skipped with a note when it is missing), `gl` at
# no driver. A run that still renders on lavapipe (the examples warn) fails, as does one that
# grows. Frames are 160x120 (the cost is per frame, not per pixel, for a leak of GPU objects,
# and small frames keep the check at about a minute per example). Exit 1 on any failure.
set -u
dir=${1:-target/debug}/examples
icd=${FRF_VK_ICD:-/usr/share/vulkan/icd.d/lvp_icd.x86_64.json}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
status=0

# Peak RSS, kB, of one headless run of example $1 with $2 frames, loader ICD list $3.
peak() {
    VK_ICD_FILENAMES=$3 /usr/bin/time -f '%M' -o "$out/rss" \
        "$dir/$1" --headless --frames "$2" --stills 0 --size 160x120 --out "$out/frames" \
        --gif "$out/frames/$1.gif" >"$out/log" 2>&1 || {
        echo "memory: $1 ($2 frames) failed:" >&2
        tail -5 "$out/log" >&2
        return 1
    }
    if grep -q lavapipe "$out/log"; then
        echo "memory: $1 rendered on lavapipe:" >&2
        grep lavapipe "$out/log" >&2
        return 1
    fi
    tail -1 "$out/rss"
}

for backend in vulkan gl; do
    if [ "$backend" = vulkan ]; then
        list=$icd
        if [ ! -f "$icd" ]; then
            echo "memory: no Vulkan ICD at $icd (apt-get install mesa-vulkan-drivers): vulkan skipped"
            continue
        fi
    else
        list=/nonexistent/no_icd.json
    fi
    for ex in volcano drop_blobs props; do
        a=$(peak "$ex" 60 "$list") || { status=1; continue; }
        b=$(peak "$ex" 240 "$list") || { status=1; continue; }
        growth=$(awk "BEGIN { printf \"%+.1f\", ($b - $a) * 100 / $a }")
        echo "memory: $backend $ex: peak RSS $a kB after 60 frames, $b kB after 240 ($growth %)"
        if [ $((b * 10)) -gt $((a * 12)) ]; then
            echo "memory: $backend $ex grows over 20 % from 60 to 240 frames" >&2
            status=1
        fi
    done
done
exit $status
