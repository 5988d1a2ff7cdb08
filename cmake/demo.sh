#!/usr/bin/env bash
# `make demo`: the main job on the embedded default (paper robot, circle trajectory).
# Each stage runs only when its command exists in this build, so the demo grows with the tool.
set -euo pipefail
cdpm="$1"; out="$2"
mkdir -p "$out"
has() { "$cdpm" help 2>/dev/null | grep -q "^  $1 "; }
echo "== modes of the paper case at the circle's centre"
"$cdpm" modes
if has synthesize; then
  echo "== synthesize the gain schedule along the circle"
  "$cdpm" synthesize --out "$out/paper-circle.json"
fi
if has validate; then
  echo "== validate it"
  "$cdpm" validate --schedule "$out/paper-circle.json"
fi
if has report; then
  echo "== the seed's study, side by side"
  "$cdpm" report --out "$out/report"
  echo "report: $out/report/index.html"
fi
