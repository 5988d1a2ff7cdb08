#!/usr/bin/env bash
# `make demo`: the main job on the embedded default (paper robot, circle trajectory, the default
# goal min-vibration; the report compares it with max-damping), then the
# stored workspace schedule driving a line across its region.
# Each stage runs only when its command exists in this build, so the demo grows with the tool.
# A failed synthesis (then the stored schedule is used) or validation does not stop the demo, but
# it then exits non-zero after printing where the report is and what failed.
set -euo pipefail
cdpm="$1"; out="$2"
mkdir -p "$out"
has() { "$cdpm" help 2>/dev/null | grep -q "^  $1 "; }
schedule_args=()
failed=()
if has modes; then
  echo "== modes of the paper case at the circle's centre"
  "$cdpm" modes
fi
if has synthesize; then
  echo "== synthesize the gain schedule along the circle (the default design, goal min-vibration)"
  if "$cdpm" synthesize --out "$out/paper-circle.json"; then
    schedule_args=(--schedule "$out/paper-circle.json")
  else
    failed+=("synthesize")
    stored="$(dirname "$0")/../schedules/paper-circle.json"
    echo "synthesize FAILED: validating and reporting the stored $stored instead"
    schedule_args=(--schedule "$stored")
  fi
fi
if has validate && [ ${#schedule_args[@]} -gt 0 ]; then
  echo "== validate it"
  "$cdpm" validate "${schedule_args[@]}" || failed+=("validate")
fi
if has simulate && [ -f "$(dirname "$0")/../schedules/paper-workspace.json" ]; then
  # The stored workspace schedule (schedules/paper-workspace.json, docs/model.md §10) drives a
  # trajectory it was never designed on: a diagonal line with a quintic time law across the region.
  root="$(dirname "$0")/.."
  echo "== the workspace schedule driving a diagonal line (not the circle)"
  "$cdpm" simulate --controller schedule --schedule "$root/schedules/paper-workspace.json" \
    --trajectory "$root/examples/trajectories/workspace-diagonal.json" --out "$out/workspace-diagonal" \
    || failed+=("simulate workspace")
  echo "   the same line without control:"
  "$cdpm" simulate --controller none --trajectory "$root/examples/trajectories/workspace-diagonal.json" \
    --out "$out/workspace-diagonal-none" || failed+=("simulate none")
fi
if has report; then
  echo "== the seed's study, side by side"
  "$cdpm" report --out "$out/report" "${schedule_args[@]}"
  echo
  echo "report: $out/report/index.html"
fi
if [ ${#failed[@]} -gt 0 ]; then
  echo "FAILED: ${failed[*]} (see above; the report shows the validation table too)"
  exit 1
fi
