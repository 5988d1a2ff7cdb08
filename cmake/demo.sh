#!/usr/bin/env bash
# `make demo`: the main job on the embedded default (paper robot, circle trajectory).
# Each stage runs only when its command exists in this build, so the demo grows with the tool.
# A failed validation does not stop the demo (the report shows the table too), but the demo then
# exits non-zero after printing where the report is.
set -euo pipefail
cdpm="$1"; out="$2"
mkdir -p "$out"
has() { "$cdpm" help 2>/dev/null | grep -q "^  $1 "; }
schedule_args=()
validation=0
if has modes; then
  echo "== modes of the paper case at the circle's centre"
  "$cdpm" modes
fi
if has synthesize; then
  echo "== synthesize the gain schedule along the circle"
  "$cdpm" synthesize --out "$out/paper-circle.json"
  schedule_args=(--schedule "$out/paper-circle.json")
fi
if has validate && [ ${#schedule_args[@]} -gt 0 ]; then
  echo "== validate it"
  "$cdpm" validate "${schedule_args[@]}" || validation=$?
fi
if has report; then
  echo "== the seed's study, side by side"
  "$cdpm" report --out "$out/report" "${schedule_args[@]}"
  echo
  echo "report: $out/report/index.html"
fi
if [ "$validation" -ne 0 ]; then
  echo "validation FAILED (see its table above, also in the report)"
fi
exit "$validation"
