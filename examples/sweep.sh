#!/usr/bin/env bash
# 8. A sweep: the first insertion for every perception error of a grid, into one results file,
#    and its report (success rate with its 95 % interval against the swept parameter).
#    `pegbt cell params round_hole` lists the paths a grid may sweep.
#    EPISODES, WORKERS and OUT change the size and the place: EPISODES=1 WORKERS=1 for a quick look.
set -euo pipefail
cd "$(dirname "$0")"
PEGBT=${PEGBT:-pegbt}
OUT=${OUT:-sweep.json}
"$PEGBT" sweep first_insertion.yaml --cell round_hole \
    --grid 'sensors.perception.error_max=[1 mm, 3 mm, 6 mm]' \
    --episodes "${EPISODES:-20}" --workers "${WORKERS:-2}" --json "$OUT"
"$PEGBT" report "$OUT" --out "${OUT%.json}.html"
