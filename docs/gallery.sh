#!/usr/bin/env bash
# Renders every model of scenes/models/models.json (one variant of each) with umbra and
# assembles docs/images/gallery.png (README "Gallery"). Needs ImageMagick's montage, which
# only this picture uses: installed here when missing, not by cmake/install-deps.sh.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
umbra="${UMBRA:-$root/build/default/umbra}"
if ! command -v montage >/dev/null; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends imagemagick
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
args=()
i=0
while read -r file; do
    i=$((i + 1))
    name="$(basename "${file%.*}")"
    out="$work/$(printf %02d "$i").png"
    (cd "$root/scenes/models" && "$umbra" render "$file" -o "$out" --width 200 --height 150 -q 2>/dev/null)
    args+=(-label "$name" "$out")
done < <(python3 -c 'import json, sys
for m in json.load(open(sys.argv[1]))["models"]:
    f = m["file"]
    if "glTF-Binary" not in f and "glTF-Embedded" not in f and "quadrangulated" not in f:
        print(f)' "$root/scenes/models/models.json")
montage "${args[@]}" -font DejaVu-Sans -pointsize 11 -geometry 200x150+2+2 -tile 6x \
    -background '#1a1a1a' -fill '#dddddd' "$root/docs/images/gallery.png"
echo "$root/docs/images/gallery.png"
