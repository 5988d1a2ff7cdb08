#!/bin/sh
# Cost growth of the design and of the simulation, for sizing a run (README "Performance").
#   bench/cost_tables.sh [BUILD_DIR] [SAMPLES] [WHAT]     (defaults: build, 8, "synthesis simulation")
# Synthesis: `cdpm-design synthesize --goal max-damping` (the default of the README's tables,
# before min-vibration became the default) otherwise with the defaults, SAMPLES samples, 2 threads, on
#   - the paper robot with n = 5, 10, 20, 40 elements per cable (N = 4), default circle;
#   - examples/robots/redundant-eight.json (N = 8) and the paper robot (N = 4) with n = 5, 10 on
#     the same circle with --ik massless (with the sag IK the eight-cable robot's lowest cable is
#     at its minimum tension at the EE end, so below it at the anchor end: the design refuses).
# One line per run: wall and CPU (user + sys) seconds, per sample, the tool's phase split
# [wall s] and whether the design met its criteria (a failed design is still a timed design).
# Simulation: BUILD_DIR/bench/simulation_bench (10 s of the paper circle with the schedule,
# n = 5, 10, 20, 40). Nothing is written to the tree. CDPM_COST_N="5 10", CDPM_COST_N8="5" limit
# the n of the N = 4 and N = 8 runs.
set -eu
build=${1:-build}
samples=${2:-8}
what=${3:-synthesis simulation}
here=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
design="$build/bin/cdpm-design"
uptime
run() {  # robot-file label N n [ik]
  sed -e "s/\"elements_per_cable\": *[0-9]*/\"elements_per_cable\": $4/" \
      "$1" > "$tmp/robot.json"
  met=yes
  /usr/bin/time -f '%e %U %S' -o "$tmp/time" "$design" synthesize --goal max-damping --robot "$tmp/robot.json" \
    --ik "${5:-sag}" --samples "$samples" --out "$tmp/s.json" > "$tmp/log" 2>&1 || met=no
  if ! grep -q 'wall time' "$tmp/log"; then echo "$2 n=$4: $(tail -1 "$tmp/log")"; return 0; fi
  wall=$(tail -1 "$tmp/time" | cut -d' ' -f1); user=$(tail -1 "$tmp/time" | cut -d' ' -f2)
  sys=$(tail -1 "$tmp/time" | cut -d' ' -f3)
  phases=$(grep -o 'wall time.*' "$tmp/log" | sed 's/^wall time [0-9.]* s on [0-9]* thread(s) //')
  awk -v r="$2" -v t="${5:-sag}" -v N="$3" -v n="$4" -v w="$wall" -v u="$user" \
      -v s="$sys" -v k="$samples" -v p="$phases" -v m="$met" \
    'BEGIN { printf "%-16s %-6s %3d %3d %8.2f %8.2f %9.3f %9.3f  %-3s %s\n", r, t, N, n, w, u + s, w / k, (u + s) / k, m, p }'
}
case "$what" in *synthesis*)
  printf '%-16s %-6s %3s %3s %8s %8s %9s %9s  %-3s %s\n' robot ik N n wall_s cpu_s wall/smp cpu/smp met "phases [wall s]"
  for n in ${CDPM_COST_N:-5 10 20 40}; do run "$here/examples/robots/paper-case.json" paper-case 4 "$n"; done
  for n in ${CDPM_COST_N8:-5 10}; do
    run "$here/examples/robots/paper-case.json" paper-case 4 "$n" massless
    run "$here/examples/robots/redundant-eight.json" redundant-eight 8 "$n" massless
  done ;;
esac
case "$what" in *simulation*)
  "$build/bench/simulation_bench" --benchmark_filter=Scheduled 2>/dev/null | grep BM_ ;;
esac
