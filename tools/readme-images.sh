#!/bin/sh
# readme-images.sh - regenerate the README's figure (doc/images/review-gain.png)
# from a real export of the bundled example pair, and the data behind it
# (doc/images/review-gain.dat: frequency and gain from the export's
# baseline.dat and variant.dat, the numbers the picture plots), which tests/readme.sh compares with a fresh
# export so the picture cannot go stale unnoticed.
#
#     sh tools/readme-images.sh [ZMPTUI]      (default: ./zmptui of this tree)
set -e
cd "$(dirname "$0")/.."
Z=${1:-./zmptui}
E=share/zmptui/examples
tmp=$(mktemp -d "${TMPDIR:-/tmp}/zmptui-readme.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
command -v gnuplot >/dev/null 2>&1 || { echo "readme-images: needs gnuplot" >&2; exit 1; }
"$Z" --batch --load "$E/gmc2500-unladen.cfg" --variant "$E/gmc2500-loaded.cfg" \
	--export "$tmp/review" >/dev/null
mkdir -p doc/images
cp "$tmp/review/gain.png" doc/images/review-gain.png
# the numbers the picture plots: frequency and gain of both curves
{ grep -v "^#" "$tmp/review/baseline.dat" | cut -f1,2; echo
  grep -v "^#" "$tmp/review/variant.dat" | cut -f1,2; } >doc/images/review-gain.dat
echo "readme-images: doc/images/review-gain.png and .dat written"
