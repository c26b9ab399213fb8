#!/usr/bin/env bash
# The screenshots of docs/edit.md and the README (docs/images/edit_*.png), made
# by `btftile edit --script` under Xvfb (issue #7: a screenshot of each GUI
# step), and the check that `btftile synth --constraints` on the constraints
# the editor saved gives the same tile set as the editor's Save.
#
#   scripts/edit_screenshots.sh [BUILD_DIR]     (default: build; needs BTFTILE_GPU=ON)
#
# Input: the holes preset at 64² in brown (3 × 3 SH bands), Planar16 tiles w = 32,
# h = 16. Prints each step's re-synthesis report. Deterministic up to the
# wall-clock seconds the panel prints.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
btftile=$build/bin/btftile
[[ -x $btftile ]] || { echo "edit_screenshots: no $btftile (build the btftile target with BTFTILE_GPU=ON)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$btftile" gen --preset holes --size 64 --seed 1 --param "color=[0.75,0.5,0.3]" -o "$work/holes.btfraw" -q
"$btftile" compress "$work/holes.btfraw" -o "$work/holes.shbtf" --light-bands 3 --view-bands 3 -q

# Exemplar texels (x right, y = row) of three holes of this exemplar.
cat > "$work/steps.txt" <<'EOF'
light 35 20
view 0 0
screenshot edit_start
# 1. Segment: flood fill from a seed in a hole; graph cut from scribbles.
segment flood 24 7 3 hole1
segment flood 36 20 3 hole2
seed fg 34 50 35 50 34 49
seed bg 28 43 31 43 34 43 37 43 40 43 28 57 31 57 34 57 37 57 40 57
seed bg 28 46 28 49 28 52 28 55 40 46 40 49 40 52 40 55
screenshot edit_segment
segment cut hole3
# 2. Drag hole1 onto the south edge of tile 0 (held: the edges of its colour light up) ...
drag hole1 to tile 0 16 0 hold
screenshot edit_drag_edge
drop
status
# ... hole2 onto an edge of the other colour, hole3 into the interior of tile 5.
drag hole2 to tile 15 16 0
status
drag hole3 to tile 5 16 16
status
screenshot edit_drag_interior
# 3. Undo / redo the last drop, save constraints and tiles.
undo
status
redo
status
expect-failures 0
expect-placements 3
save
# 4. Colour tuning of the background (the features keep their colours).
tune 150 1.5
screenshot edit_tuning
tune 0 1
quit
EOF
xvfb-run -a "$btftile" edit "$work/holes.shbtf" --set planar16 --tile-size 32 --edge-height 16 --seed 1 \
  --script "$work/steps.txt" --screenshots "$work/shots" --tiles "$work/edited.btftiles" \
  --constraints "$work/edited.json" --width 1100 --height 580 --hidden

"$btftile" synth "$work/holes.shbtf" -o "$work/synth.btftiles" --set planar16 --tile-size 32 --edge-height 16 \
  --seed 1 --gpu off --constraints "$work/edited.json" -q
# Same tiles: every byte after the JSON header (which holds times and provenance).
python3 - "$work/edited.btftiles" "$work/synth.btftiles" <<'EOF'
import struct, sys
def body(path):
    data = open(path, 'rb').read()
    header = struct.unpack_from('<I', data, 8)[0]
    start = 12 + header  # the header text is padded so the arrays stay aligned
    return data[start:]
a, b = (body(p) for p in sys.argv[1:3])
if a != b:
    sys.exit('edit_screenshots: btftile synth --constraints differs from btftile edit\'s Save')
print(f'edit_screenshots: btftile synth --constraints gives the same tile set ({len(a)} bytes after the header)')
EOF

mkdir -p "$root/docs/images"
for f in "$work"/shots/edit_*.png; do
  cp "$f" "$root/docs/images/"
  echo "$(basename "$f"): $(stat -c %s "$f") bytes"
done
