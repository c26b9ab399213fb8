#!/usr/bin/env bash
# The main job on built-in data: installs what is missing, builds, generates
# two synthetic BTFs, compresses them to SH-BTFs and writes, for a few
# (light, view) directions, ground truth | reconstruction | 4×|difference|
# images; synthesizes a Wang BTF tile set from each; dresses two procedural
# shapes with Wang cells (previews); renders both dressed shapes under a point
# light and the procedural sky, with and without macroscale shadows, and puts
# the renders on one contact sheet. Everything goes into out/. Needs nothing
# from outside the repository. BTFTILE_DEMO_SIZE sets the exemplar size.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh --target btftile  # the tests are built by scripts/test.sh
bin=build/bin/btftile
out=out
mkdir -p "$out"

size=${BTFTILE_DEMO_SIZE:-96}
for preset in wrinkles holes; do
  echo "== $preset: generate ${size}×${size} texels × 81×81 directions"
  "$bin" gen --preset "$preset" --size "$size" --dirs ubo2003 --seed 7 -o "$out/$preset.btfraw"
  echo "== $preset: compress at 5×5 bands (CLS, 8 bit)"
  "$bin" compress "$out/$preset.btfraw" -o "$out/$preset.shbtf" --light-bands 5 --view-bands 5 \
    --report-json "$out/$preset.compress.json"
  for dirs in "0,0 0,0" "45,90 0,0" "60,180 30,0" "30,45 60,225"; do
    read -r light view <<<"$dirs"
    name="$out/${preset}_l${light/,/_}_v${view/,/_}.png"
    "$bin" decode "$out/$preset.shbtf" --truth "$out/$preset.btfraw" --light "$light" --view "$view" -o "$name"
  done
  echo "== $preset: synthesize 96 Wang BTF tiles (surface96, 32×32 texels, edge height 8)"
  "$bin" synth "$out/$preset.shbtf" -o "$out/$preset.btftiles" --set surface96 --tile-size 32 --edge-height 8
  "$bin" preview "$out/$preset.btftiles" --grid 6x6 --light 40,30 --view 0,0 -o "$out/${preset}_tiles.png"
done
for shape in three-holes torus; do
  echo "== dress procedural:$shape (polycube / analytic map, Wang cells, canonical tile ids)"
  "$bin" dress "procedural:$shape" -o "$out/$shape.btfdress" --preview "$out/${shape}_cells.png"
  "$bin" info "$out/$shape.btfdress"
done
# One scene per (shape, lighting); both tile sets are listed so `btftile view`
# switches between them with the number keys.
scene() {  # scene <shape> <first tile set> <second> <lights json>
  cat <<JSON
{"objects": [{"mesh": "procedural:$1", "dressing": "$1.btfdress",
              "tile_sets": ["$2.btftiles", "$3.btftiles"], "tiles_per_cell": 1}],
 "camera": {"auto": true, "azimuth_deg": 35, "elevation_deg": 30, "fov_deg": 35},
 "lights": [$4],
 "output": {"width": 480, "height": 360, "tone_map": "aces", "exposure": 0}}
JSON
}
point='{"type": "point", "position": [3, 4, 5], "intensity": [80, 80, 80], "shadows": true}'
sky='{"type": "environment", "map": "sky", "scale": 1, "shadows": false, "sh_bands": 5}'
skyShadows='{"type": "environment", "map": "sky", "scale": 1, "shadows": true, "sampler": "q2tree", "samples": 50}'
renders=()
for pair in "three-holes wrinkles holes" "torus holes wrinkles"; do
  read -r shape first second <<<"$pair"
  for lighting in point sky sky-shadows; do
    case $lighting in
      point) lights=$point ;;
      sky) lights=$sky ;;
      *) lights=$skyShadows ;;
    esac
    file="$out/${shape}_${lighting}.json"
    scene "$shape" "$first" "$second" "$lights" >"$file"
    echo "== render $shape ($first tiles) under $lighting"
    "$bin" render "$file" -o "$out/render_${shape}_${lighting}.png"
    renders+=("$out/render_${shape}_${lighting}.png")
  done
done
if command -v oiiotool >/dev/null; then
  oiiotool "${renders[@]}" --mosaic 3x2 -o "$out/contact_sheet.tmp.png" && mv "$out/contact_sheet.tmp.png" "$out/contact_sheet.png"
fi
echo "demo: BTF images (truth | decoded | 4×|difference|), tile previews, dressing previews, renders and"
echo "      contact_sheet.png in $out/ (live: build/bin/btftile view $out/torus_sky.json):"
ls -1 "$out"/*.png
