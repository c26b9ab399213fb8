#!/usr/bin/env bash
# Regenerates the README's demo picture: runs scripts/demo.sh (built-in data
# only) and shrinks its contact sheet into docs/images/ (written atomically).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/demo.sh
mkdir -p docs/images
oiiotool out/contact_sheet.png --resize 960x0 -o docs/images/demo_contact_sheet.tmp.png
mv docs/images/demo_contact_sheet.tmp.png docs/images/demo_contact_sheet.png
ls -l docs/images/demo_contact_sheet.png
