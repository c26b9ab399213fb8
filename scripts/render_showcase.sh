#!/usr/bin/env bash
# The rendering showcase of issue #5 (acceptance: "bunny.obj, 3holes.obj and
# Laurana.obj, each dressed with every synthetic preset, render under a point
# light and under grace.hdr"; paper §4.2, §5.4). For every synthetic preset
# (`btftile gen --help`): gen → compress (SH BTF) → synth (Surface96 Wang
# tiles); for each shared mesh: dress (polycube map, ~300 cells); then every
# (mesh, preset) pair is rendered by `btftile render` under a point light and
# under grace.hdr (SH environment, frequency domain) into out/showcase/, with
# the seconds of every step in out/showcase/timings.tsv and a contact sheet
# (rows: meshes; columns: presets × {point, grace}) made with oiiotool when it
# is installed (openimageio-tools), skipped otherwise.
#
# Not run by the tests; takes minutes. Knobs (environment variables):
#   BTFTILE_BIN            btftile binary (default build/bin/btftile)
#   BTFTILE_SHARED         the shared/ folder with data/meshes and data/env (default ../shared)
#   SHOWCASE_EXEMPLAR      exemplar texels per side (default 64)
#   SHOWCASE_TILE_SIZE     tile size w (default 32; edge height w/4)
#   SHOWCASE_BANDS         SH bands, light = view (default 5)
#   SHOWCASE_SIZE          image WIDTHxHEIGHT (default 480x360)
#   SHOWCASE_DEVICE        cpu, gpu or auto (default auto)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BTFTILE_BIN:-build/bin/btftile}
shared=${BTFTILE_SHARED:-../shared}
exemplar=${SHOWCASE_EXEMPLAR:-64}
tile=${SHOWCASE_TILE_SIZE:-32}
bands=${SHOWCASE_BANDS:-5}
size=${SHOWCASE_SIZE:-480x360}
device=${SHOWCASE_DEVICE:-auto}
width=${size%x*}
height=${size#*x}
out=out/showcase
meshes=(bunny 3holes Laurana)
env_map="$shared/data/env/grace.hdr"

[[ -x "$bin" ]] || { echo "render_showcase: $bin not found (build it: scripts/bootstrap.sh --target btftile)" >&2; exit 1; }
for m in "${meshes[@]}"; do
  [[ -f "$shared/data/meshes/$m.obj" ]] || { echo "render_showcase: $shared/data/meshes/$m.obj is missing" >&2; exit 1; }
done
[[ -f "$env_map" ]] || { echo "render_showcase: $env_map is missing" >&2; exit 1; }
mkdir -p "$out"
out_abs=$(realpath "$out")
env_abs=$(realpath "$env_map")

# The presets as `btftile gen --help` lists them ("Preset: a, b, c").
read -r -a presets <<<"$("$bin" gen --help | sed -n 's/.*Preset: //p' | tr -d ',')"
[[ ${#presets[@]} -gt 0 ]] || { echo "render_showcase: no presets in 'btftile gen --help'" >&2; exit 1; }

timings="$out/timings.tsv"
printf 'step\tmesh\tpreset\tlight\tseconds\n' >"$timings"
# timed STEP MESH PRESET LIGHT -- command...: runs it and appends its seconds.
timed() {
  local step=$1 mesh=$2 preset=$3 light=$4
  shift 5
  local t0 t1
  t0=$(date +%s.%N)
  "$@" >/dev/null
  t1=$(date +%s.%N)
  local s
  s=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
  printf '%s\t%s\t%s\t%s\t%s\n' "$step" "$mesh" "$preset" "$light" "$s" >>"$timings"
  echo "  $step $mesh $preset $light: $s s"
}

for p in "${presets[@]}"; do
  echo "== tile set $p (${exemplar}² exemplar, $bands bands, w $tile)"
  timed gen - "$p" - -- "$bin" -q gen --preset "$p" --size "$exemplar" -o "$out/$p.btfraw"
  timed compress - "$p" - -- "$bin" -q compress "$out/$p.btfraw" -o "$out/$p.shbtf" \
    --light-bands "$bands" --view-bands "$bands"
  rm -f "$out/$p.btfraw"
  timed synth - "$p" - -- "$bin" -q synth "$out/$p.shbtf" -o "$out/$p.btftiles" --set surface96 \
    --tile-size "$tile" --edge-height $((tile / 4)) --patch-size "$tile"
done

for m in "${meshes[@]}"; do
  echo "== dress $m"
  timed dress "$m" - - -- "$bin" -q dress "$shared/data/meshes/$m.obj" --tiles 300 -o "$out/$m.btfdress"
  # A point light above and in front of the mesh: its bounding box from the OBJ.
  read -r cx cy cz r < <(awk '$1 == "v" {
      for (i = 2; i <= 4; ++i) { if (n == 0 || $i < lo[i]) lo[i] = $i; if (n == 0 || $i > hi[i]) hi[i] = $i }
      ++n }
    END { dx = hi[2] - lo[2]; dy = hi[3] - lo[3]; dz = hi[4] - lo[4]
      printf "%g %g %g %g\n", (lo[2] + hi[2]) / 2, (lo[3] + hi[3]) / 2, (lo[4] + hi[4]) / 2,
             sqrt(dx * dx + dy * dy + dz * dz) / 2 }' "$shared/data/meshes/$m.obj")
  px=$(awk -v c="$cx" -v r="$r" 'BEGIN { print c + 1.0 * r }')
  py=$(awk -v c="$cy" -v r="$r" 'BEGIN { print c + 2.0 * r }')
  pz=$(awk -v c="$cz" -v r="$r" 'BEGIN { print c + 2.0 * r }')
  pi=$(awk -v r="$r" 'BEGIN { print 9 * r * r }')
  for p in "${presets[@]}"; do
    for light in point grace; do
      if [[ $light == point ]]; then
        light_json="{\"type\": \"point\", \"position\": [$px, $py, $pz], \"intensity\": [$pi, $pi, $pi]}"
      else
        light_json="{\"type\": \"environment\", \"map\": \"$env_abs\", \"sh_bands\": $bands}"
      fi
      scene="$out/${m}_${p}_$light.json"
      cat >"$scene" <<EOF
{
  "objects": [{"mesh": "$(realpath "$shared/data/meshes/$m.obj")", "dressing": "$out_abs/$m.btfdress",
               "tile_sets": ["$out_abs/$p.btftiles"]}],
  "camera": {"auto": true, "azimuth_deg": 30, "elevation_deg": 20, "fov_deg": 40},
  "lights": [$light_json],
  "output": {"width": $width, "height": $height, "tone_map": "reinhard", "exposure": 0}
}
EOF
      timed render "$m" "$p" "$light" -- "$bin" -q render "$scene" -o "$out/${m}_${p}_$light.png" --device "$device"
    done
  done
done

if command -v oiiotool >/dev/null; then
  images=()
  for m in "${meshes[@]}"; do
    for p in "${presets[@]}"; do images+=("$out/${m}_${p}_point.png" "$out/${m}_${p}_grace.png"); done
  done
  oiiotool "${images[@]}" --mosaic:pad=4 "$((2 * ${#presets[@]}))x${#meshes[@]}" -o "$out/contact_sheet.png"
  echo "render_showcase: contact sheet $out/contact_sheet.png (rows: ${meshes[*]}; columns: each preset point | grace)"
else
  echo "render_showcase: oiiotool not installed (openimageio-tools): no contact sheet"
fi
echo "render_showcase: images in $out/, seconds per step in $timings"
