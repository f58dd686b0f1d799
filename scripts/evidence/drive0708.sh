#!/bin/bash
# Evidence for docs/evidence-drive-0708.md: dgpos integrate on ../shared/data/drive-0708 with
# full GNSS and with 15-s / 30-s outages every 60 s, with and without the non-holonomic
# constraint, and the CKF vs adaptive KF comparison. Usage (from the repo root, after a build):
#   scripts/evidence/drive0708.sh [build/bin/dgpos] [OUTDIR]
set -euo pipefail
DGPOS=${1:-build/bin/dgpos}
OUT=${2:-/tmp/dgpos-evidence-drive0708}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
PY=/usr/bin/python3
G=$ROOT/../shared/data/drive-0708/converted/gnss_rtk.txt
CFG=$ROOT/configs/drive-0708.yaml
mkdir -p "$OUT"
$PY "$ROOT/scripts/evidence/make_outages.py" "$G" "$OUT/gnss_out15.txt" --length 15 --period 60 >/dev/null
$PY "$ROOT/scripts/evidence/make_outages.py" "$G" "$OUT/gnss_out30.txt" --length 30 --period 60 >/dev/null
run() {  # name gnss-file [extra args]
  local n=$1 g=$2; shift 2
  "$DGPOS" integrate --config "$CFG" --gnss "$g" --gnss-format kfgins --out "$OUT/$n.smoothed.csv" \
    --forward-out "$OUT/$n.forward.csv" --log "$OUT/$n.log.csv" -q "$@"
  local o=""
  [ "$g" != "$G" ] && o="--outages $g"
  for k in forward smoothed; do
    $PY "$ROOT/scripts/evidence/drive0708_eval.py" "$OUT/$n.$k.csv" "$G" $o --label "$n $k" --json "$OUT/$n.$k.json"
  done
}
run full "$G"
run full_nonhc "$G" --set nhc.enabled=false
run out15 "$OUT/gnss_out15.txt"
run out15_nonhc "$OUT/gnss_out15.txt" --set nhc.enabled=false
run out30 "$OUT/gnss_out30.txt"
run out30_nonhc "$OUT/gnss_out30.txt" --set nhc.enabled=false
run out15_nonhc_notoff "$OUT/gnss_out15.txt" --set nhc.enabled=false --set states.time_offset=false
run out15_adaptive "$OUT/gnss_out15.txt" --adaptive
run full_adaptive "$G" --adaptive
