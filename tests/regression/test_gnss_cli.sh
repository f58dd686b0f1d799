#!/usr/bin/env bash
# dgpos lambda (RTKLIB's published n = 10 vector), dgpos adop (GPS-only 12 epochs to 0.3,
# navigation grade 3 / 6, tactical 12, eq. 5.7 closed form, SVG plot), and usage/data
# errors: exit 2, no output left behind.
set -euo pipefail
DGPOS="${DGPOS:-dgpos}"
SRC="${DGPOS_SOURCE_DIR:-$(dirname "$0")/../..}"
PY=/usr/bin/python3
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
"$PY" - "$SRC/data/golden/gnss/lambda_rtklib_vectors.json" "$T/p.json" <<'PYEOF'
import json, sys
c = json.load(open(sys.argv[1]))["cases"][1]
json.dump({"float": c["float"], "Q": c["Q"], "candidates": 2}, open(sys.argv[2], "w"))
PYEOF
"$DGPOS" lambda --in "$T/p.json" --out "$T/r.json"
"$PY" - "$SRC/data/golden/gnss/lambda_rtklib_vectors.json" "$T/r.json" <<'PYEOF'
import json, sys
c = json.load(open(sys.argv[1]))["cases"][1]; r = json.load(open(sys.argv[2]))
assert r["candidates"] == c["candidates"], "candidates differ"
assert all(abs(a - b) < 2e-6 * b for a, b in zip(r["sqnorm"], c["sqnorm"])), "sqnorm differ"
PYEOF
"$DGPOS" adop --imu none --sats 5 --epochs 20 --out "$T/adop.csv" --plot "$T/adop.svg"
head -1 "$T/adop.csv" | grep -q "^epoch,t_s,adop"
k=$(awk -F, 'NR > 1 && $3 <= 0.3 {print $1; exit}' "$T/adop.csv")
[ "$k" = "12" ] || { echo "GPS-only ADOP 0.3 after $k epochs, thesis 12"; exit 1; }
awk -F, 'NR > 1 { d = $3 - $5; if (d < 0) d = -d; if (d > 1e-6) exit 1 }' "$T/adop.csv"
grep -q "<svg" "$T/adop.svg"
# Navigation grade (thesis §5.3: ~3 s good, ~6 s poor geometry), tactical no gain.
for case in "navigation good 3" "navigation poor 6" "tactical good 12" "tactical poor 12"; do
  set -- $case
  "$DGPOS" adop --imu "$1" --geometry "$2" --sats 5 --epochs 20 --out "$T/adop_$1_$2.csv"
  k=$(awk -F, 'NR > 1 && $3 <= 0.3 {print $1; exit}' "$T/adop_$1_$2.csv")
  [ "$k" = "$3" ] || { echo "$1 $2: ADOP 0.3 after $k epochs, expected $3"; exit 1; }
done
"$DGPOS" adop --imu navigation --ins-accumulation bogus --out "$T/bad_acc.csv" 2> /dev/null && { echo "bad --ins-accumulation accepted"; exit 1; }
[ ! -e "$T/bad_acc.csv" ]
set +e
"$DGPOS" adop --imu gyro --out "$T/bad.csv" 2> /dev/null; rc1=$?
echo '{"float":[0.3,0.4],"Q":[[1,2],[2,1]]}' > "$T/bad.json"
"$DGPOS" lambda --in "$T/bad.json" --out "$T/bad_r.json" 2> "$T/err.txt"; rc2=$?
"$DGPOS" rtk --rover x.obs --base y.obs --nav z.nav --base-xyz 1,2 --out "$T/bad.pos" 2> /dev/null; rc3=$?
set -e
[ "$rc1" -eq 2 ] && [ "$rc2" -eq 2 ] && [ "$rc3" -eq 2 ] || { echo "exit codes $rc1 $rc2 $rc3, expected 2"; exit 1; }
grep -q "positive definite" "$T/err.txt"
[ ! -e "$T/bad.csv" ] && [ ! -e "$T/bad_r.json" ] && [ ! -e "$T/bad.pos" ]
echo OK
