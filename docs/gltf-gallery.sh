#!/usr/bin/env bash
# Renders glTF sample models with umbra and puts each render beside the Khronos reference
# screenshot that ships in the model's screenshot/ folder, both scaled to one height and
# labelled, into docs/images/gltf/<Name>.png (README "glTF gallery").
#
#   docs/gltf-gallery.sh [NAME ...]       default: the list below, from scenes/models/gltf/
#
# Each render has the screenshot's aspect ratio, HEIGHT pixels high. Environment: UMBRA (the
# binary, default build/default/umbra), HEIGHT (200), SAMPLES (4), BACKEND (gpu; cpu also
# works), TIMEOUT (seconds per render, 180). A model that does not render (umbra refuses it,
# crashes or times out) gets a tile with umbra's message instead, and the script goes on;
# it exits 1 at the end if any did. It prints each model's time and umbra's warnings, and
# the total. Needs ImageMagick (montage, convert, identify), which only these pictures use:
# installed here when missing, not by cmake/install-deps.sh. Renders take the CPU: on a
# shared machine run it as `flock /tmp/umbra-build.lock docs/gltf-gallery.sh`.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
umbra="${UMBRA:-$root/build/default/umbra}"
height="${HEIGHT:-200}"
samples="${SAMPLES:-4}"
backend="${BACKEND:-gpu}"
limit="${TIMEOUT:-180}"
models_dir="$root/scenes/models/gltf"
out_dir="$root/docs/images/gltf"

models=(
    # Added for the gallery (issue 13)
    AlphaBlendModeTest NormalTangentTest NormalTangentMirrorTest TextureTransformTest
    TextureTransformMultiTest UnlitTest TextureLinearInterpolationTest TextureEncodingTest
    EmissiveStrengthTest AttenuationTest SpecularTest TransmissionRoughnessTest WaterBottle
    GlassVaseFlowers GlassHurricaneCandleHolder TransmissionTest
    # Already in scenes/models/gltf
    MetalRoughSpheresNoTextures LightsPunctualLamp IridescenceSuzanne ToyCar Duck Avocado
    CesiumMilkTruck Fox Suzanne TextureSettingsTest TextureCoordinateTest VertexColorTest
    NegativeScaleTest OrientationTest MultiUVTest
)
if [ $# -gt 0 ]; then models=("$@"); fi

# The real ImageMagick convert: some machines put a stand-in of that name first on PATH.
convert_bin=""
find_convert() {
    local c
    for c in "$(command -v convert || true)" /usr/bin/convert; do
        if [ -n "$c" ] && "$c" -version 2>/dev/null | grep -q "^Version: ImageMagick"; then
            convert_bin="$c"
            return 0
        fi
    done
    return 1
}
if ! command -v montage >/dev/null || ! command -v identify >/dev/null || ! find_convert; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends imagemagick \
        fonts-dejavu-core
    find_convert || { echo "gltf-gallery.sh: no ImageMagick convert" >&2; exit 1; }
fi
[ -x "$umbra" ] || { echo "gltf-gallery.sh: no $umbra (build first)" >&2; exit 1; }

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$out_dir"
font=(-font DejaVu-Sans)

# A grey tile of the given size saying why there is no picture.
placeholder() {  # WIDTH HEIGHT TEXT OUT
    "$convert_bin" -size "$1x$2" -background '#3a1a1a' -fill '#f0d0d0' "${font[@]}" \
        -pointsize 12 -gravity center caption:"$(echo "$3" | fold -s -w $(($1 / 8)))" "$4"
}

model_file() {  # NAME: the glTF of the model's one copied variant
    local f
    for f in "scenes/models/gltf/$1/glTF/$1.gltf" "scenes/models/gltf/$1/glTF-Binary/$1.glb"; do
        if [ -f "$root/$f" ]; then echo "$f"; return 0; fi
    done
    return 1
}

start=$SECONDS
failed=()
for name in "${models[@]}"; do
    t0=$(date +%s%N)
    shot=""
    for s in "$models_dir/$name"/screenshot/screenshot.{png,jpg,gif}; do
        if [ -f "$s" ]; then shot="$s"; break; fi
    done
    # The render takes the screenshot's aspect ratio (even width, within 1:2 .. 2:1).
    width=$((height * 4 / 3))
    if [ -n "$shot" ]; then
        read -r sw sh < <(identify -quiet -format '%w %h\n' "${shot}[0]" | head -n 1)
        width=$(((height * sw / sh + 1) / 2 * 2))
        width=$((width < height / 2 ? height / 2 : width > height * 2 ? height * 2 : width))
    fi
    render="$work/$name-umbra.png"
    reference="$work/$name-khronos.png"
    log="$work/$name.log"
    status="ok"
    : >"$log"
    rc=0
    if file="$(model_file "$name")"; then
        (cd "$root" && timeout "$limit" "$umbra" render "$file" -o "$render" \
            --width "$width" --height "$height" --samples "$samples" --backend "$backend" \
            >/dev/null) 2>"$log" || rc=$?
    else
        placeholder "$width" "$height" "no model $name in scenes/models/gltf" "$render"
        status="no model"
    fi
    if [ "$rc" -ne 0 ]; then
        reason="$(grep -v 'warning:' "$log" | tail -n 1 | sed "s|^umbra: ||; s|^$file: ||" || true)"
        [ "$rc" -eq 124 ] && reason="timed out after ${limit} s"
        [ -n "$reason" ] || reason="exit status $rc"
        rm -f "$render"
        placeholder "$width" "$height" "umbra did not render $name: $reason" "$render"
        status="failed: $reason"
    fi
    if [ -n "$shot" ]; then
        "$convert_bin" -quiet "${shot}[0]" -resize "x$height" "$reference"
    else
        placeholder "$width" "$height" "no screenshot/ for $name" "$reference"
    fi
    [ "$status" = "ok" ] || failed+=("$name")
    # One row: the two pictures at one height, labelled, the model's name above (as wide
    # as it needs: a tall screenshot makes a narrow pair).
    montage -label umbra "$render" -label Khronos "$reference" "${font[@]}" -pointsize 12 \
        -tile 2x1 -geometry "x$height+3+3" -background '#1a1a1a' -fill '#dddddd' \
        "$work/$name-pair.png"
    "$convert_bin" -background '#1a1a1a' -fill '#dddddd' "${font[@]}" -pointsize 18 \
        \( label:"$name" -bordercolor '#1a1a1a' -border 8x4 \) "$work/$name-pair.png" \
        -gravity center -append -strip -define png:exclude-chunks=date,time \
        -define png:compression-level=9 "$work/$name-row.png"
    mv "$work/$name-row.png" "$out_dir/$name.png"
    warnings=$(grep -c 'warning:' "$log" || true)
    ms=$((($(date +%s%N) - t0) / 1000000))
    note=""
    if [ "$warnings" -gt 0 ]; then note=", $warnings warnings"; fi
    printf '%-32s %4d.%d s  %s%s\n' "$name" $((ms / 1000)) $((ms % 1000 / 100)) "$status" "$note"
    grep 'warning:' "$log" | sed "s|^umbra: warning: ||; s|^$file: ||; s|^|    |" || true
done
total=0
for name in "${models[@]}"; do total=$((total + $(stat -c %s "$out_dir/$name.png"))); done
echo "${#models[@]} models in $((SECONDS - start)) s (height $height, $samples samples," \
    "$backend backend), $((total / 1024)) KiB in $out_dir"
if [ ${#failed[@]} -gt 0 ]; then
    echo "not rendered: ${failed[*]}"
    exit 1
fi
