#!/usr/bin/env bash
# Regenerates the committed example benchmark report (issue #6):
#   btftile bench all --quick --out docs/bench-example
# then drops the run's scratch inputs (scratch/: generated BTFs, megabytes)
# and checks that every chart stays small enough to commit (< 60 KB each,
# < 1 MB in all); a chart over the cap is re-plotted smaller from its own
# gnuplot script. Everything in the folder comes from the run itself.
# Usage: scripts/bench_report.sh [--bin PATH] [--out DIR]
#   --bin  the btftile binary (default: build/bin/btftile, built by
#          scripts/bootstrap.sh when missing)
#   --out  the report folder (default: docs/bench-example)
set -euo pipefail
cd "$(dirname "$0")/.."

bin=build/bin/btftile
out=docs/bench-example
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bin) bin="$2"; shift ;;
    --out) out="$2"; shift ;;
    *) echo "bench_report.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
if [[ ! -x "$bin" ]]; then
  scripts/bootstrap.sh --target btftile
  bin=build/bin/btftile
fi

max_png=$((60 * 1024))
max_total=$((1024 * 1024))

rm -rf "$out"
mkdir -p "$out"
start=$(date +%s)
"$bin" bench all --quick --out "$out"
echo "bench_report: bench all --quick took $(($(date +%s) - start)) s"
rm -rf "$out/scratch"

# Re-plot any chart over the cap at 3/4 of the size (the gnuplot script beside
# each PNG writes it relative to the folder).
for png in "$out"/*.png; do
  [[ -e "$png" ]] || continue
  if [[ $(stat -c %s "$png") -gt $max_png ]]; then
    script="${png%.png}.gnuplot"
    echo "bench_report: $png is $(stat -c %s "$png") bytes, re-plotting at 675x450"
    sed -i 's/pngcairo size 900,600/pngcairo size 675,450/' "$script"
    (cd "$out" && gnuplot "$(basename "$script")")
  fi
  if [[ $(stat -c %s "$png") -gt $max_png ]]; then
    echo "bench_report: $png is still $(stat -c %s "$png") bytes (cap $max_png)" >&2
    exit 1
  fi
done
total=$(du -sb "$out" | cut -f1)
echo "bench_report: $out holds $(ls "$out" | wc -l) files, $total bytes"
if [[ $total -gt $max_total ]]; then
  echo "bench_report: $out is over $max_total bytes" >&2
  exit 1
fi
