#!/usr/bin/env bash
# The main job end to end (issue 8): the bundled demo mission, a mission simulated with other
# site/heading/seed values through `dgpos run`, GNU-parallel batch, the report and the
# comparison (compare.html, report.compare) rendered in headless Chromium, and bad mission
# input (exit 2 naming FILE:LINE, nothing left behind).
set -u
DGPOS=${DGPOS:?}; SRC=${DGPOS_SOURCE_DIR:?}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok() { pass=$((pass+1)); }
bad() { echo "FAIL: $*"; fail=$((fail+1)); }
py=/usr/bin/python3

# 1. Demo: thresholds of issue 8 (EO position RMS <= 0.15 m horizontal, <= 0.20 m
# vertical; check-point STD <= 0.3 m per axis), read from summary.json.
if "$DGPOS" demo --out "$tmp/demo" -q > "$tmp/demo.txt" 2>&1; then ok; else bad "demo exit"; cat "$tmp/demo.txt"; fi
grep -q "EO minus reference" "$tmp/demo.txt" && ok || bad "demo prints no results table"
for f in trajectory.csv sbet.out eo.csv eo_pix4d.csv eo_metashape.txt eo_micmac.txt ground.csv checkpoints.csv calib.json summary.json report.html gnss.pos; do
  [ -s "$tmp/demo/results/$f" ] && ok || bad "demo output $f missing"
done
$py - "$tmp/demo/results/summary.json" <<'PY' && ok || bad "demo accuracy"
import json, sys
s = json.load(open(sys.argv[1]))
st = {x["name"]: x["figures"] for x in s["stages"]}
v = st["eo"]["vs_reference"]; c = st["georef"]["checkpoints"]
hz = (v["east_m"]["rms"] ** 2 + v["north_m"]["rms"] ** 2) ** 0.5
checks = [("EO horizontal rms", hz, 0.15),
          ("EO height rms", v["height_m"]["rms"], 0.20), ("cp E std", c["de_m"]["std"], 0.3),
          ("cp N std", c["dn_m"]["std"], 0.3), ("cp H std", c["dh_m"]["std"], 0.3),
          ("delay error ms", abs(st["calibrate"]["delay_ms"] - 85.0), 5.0)]
bad = [f"{n} = {x:.4f} > {t}" for n, x, t in checks if not x <= t]
print("demo:", ", ".join(f"{n} {x:.3f}" for n, x, t in checks))
sys.exit(1 if bad else print("\n".join(bad)) or 0)
PY
if command -v chromium >/dev/null 2>&1; then
  # One retry: a starved headless browser on a loaded 2-core machine can miss its time budget.
  bash "$SRC/scripts/check-report.sh" "$tmp/demo/results/report.html" ||
    bash "$SRC/scripts/check-report.sh" "$tmp/demo/results/report.html" && ok || bad "report does not render cleanly"
elif [ "${CI:-}" = true ]; then bad "chromium missing in CI"; else echo "note: chromium absent, report render not checked"; fi

# 1b. The comparison (thesis Table 3.2): `dgpos compare` writes compare.csv and compare.html;
# on the demo (flight vibration of the thesis' level) an FIR band-limit lowers the azimuth RMS.
"$DGPOS" compare -q "$tmp/demo/mission/mission.yaml" --methods none,hann --no-akf --calibration each \
  --set processing.delay_from=positions --out "$tmp/cmp" > "$tmp/cmp.txt" 2>&1 && ok || { bad "compare"; cat "$tmp/cmp.txt"; }
$py - "$tmp/cmp/compare.csv" <<'PY' && ok || bad "compare.csv"
import csv, sys
rows = {r["method"]: r for r in csv.DictReader(open(sys.argv[1]))}
none, hann = float(rows["none"]["azimuth_rms_arcsec"]), float(rows["hann"]["azimuth_rms_arcsec"])
print("compare: azimuth rms none %.2f\", hann %.2f\"" % (none, hann))
sys.exit(0 if len(rows) == 2 and int(rows["hann"]["n_photos"]) > 50 and hann < none else 1)
PY
grep -q 'svg class="xy bar"' "$tmp/cmp/compare.html" && ok || bad "compare.html has no bar chart"
# `dgpos run` into that folder shows its compare.csv in report.html; report.compare runs it.
"$DGPOS" run -q "$tmp/demo/mission/mission.yaml" --set processing.delay_from=positions --out "$tmp/cmp" \
  > "$tmp/cmprun.txt" 2>&1 && ok || { bad "run with compare.csv"; cat "$tmp/cmprun.txt"; }
grep -q "Prefiltering methods and CKF vs AKF" "$tmp/cmp/report.html" && ok || bad "report.html lacks the comparison"
"$DGPOS" run -q "$tmp/demo/mission/mission.yaml" --set processing.delay_from=positions --set 'report.compare=[hann]' \
  --out "$tmp/cmprc" > "$tmp/cmprc.txt" 2>&1 && ok || { bad "run with report.compare"; cat "$tmp/cmprc.txt"; }
[ "$(grep -c '^hann,' "$tmp/cmprc/compare.csv" 2>/dev/null)" = 2 ] && ok || bad "report.compare: compare.csv (hann ckf + akf)"
grep -q "Calibrated once" "$tmp/cmprc/report.html" && ok || bad "report.compare: report lacks the comparison notes"
[ ! -e "$tmp/cmprc/compare-runs" ] && ok || bad "report.compare left its runs behind"
if command -v chromium >/dev/null 2>&1; then
  bash "$SRC/scripts/check-report.sh" "$tmp/cmp/compare.html" ||
    bash "$SRC/scripts/check-report.sh" "$tmp/cmp/compare.html" && ok || bad "compare.html does not render cleanly"
  bash "$SRC/scripts/check-report.sh" "$tmp/cmprc/report.html" ||
    bash "$SRC/scripts/check-report.sh" "$tmp/cmprc/report.html" && ok || bad "report.html with the comparison does not render"
fi

# 2. Another site, heading and seed through `dgpos simulate` + `dgpos run`.
"$DGPOS" simulate -q --set seed=11 --set site.lat_deg=46.5 --set site.lon_deg=7.4 --set strips.heading_deg=0 \
  --out "$tmp/alps" > /dev/null 2>&1 && ok || bad "simulate with --set"
# The demo's processing (dgpos demo sets these two): with the thesis-level flight vibration
# an unfiltered run has ~95" heading error (docs/thesis-reproduction.md), and the attitude
# delay scan is ill-conditioned on the turbulence-free strips.
"$DGPOS" run -q "$tmp/alps/mission.yaml" --set processing.prefilter=ls+denoise --set processing.delay_from=positions \
  --out "$tmp/alps-out" > "$tmp/alps.txt" 2>&1 && ok || { bad "run alps"; cat "$tmp/alps.txt"; }
$py - "$tmp/alps-out/summary.json" <<'PY' && ok || bad "alps accuracy"
import json, sys
s = json.load(open(sys.argv[1])); st = {x["name"]: x["figures"] for x in s["stages"]}
t = st["truth"]; c = st["georef"]["checkpoints"]
print("alps: truth rms E/N/U %.3f %.3f %.3f m, heading %.1f\"; cp std %.3f %.3f %.3f m" % (
    t["east_m"]["rms"], t["north_m"]["rms"], t["up_m"]["rms"], t["heading_arcsec"]["rms"],
    c["de_m"]["std"], c["dn_m"]["std"], c["dh_m"]["std"]))
ok = t["east_m"]["rms"] < 0.3 and t["north_m"]["rms"] < 0.3 and t["heading_arcsec"]["rms"] < 60 and max(
    c["de_m"]["std"], c["dn_m"]["std"], c["dh_m"]["std"]) < 1.0
sys.exit(0 if ok else 1)
PY

# 3. Batch through GNU parallel: two missions, one folder each.
printf '%s\n%s\n' "$tmp/demo/mission/mission.yaml" "$tmp/alps/mission.yaml" > "$tmp/list.txt"
"$DGPOS" batch "$tmp/list.txt" --out "$tmp/batch" -j 2 > "$tmp/batch.txt" 2>&1 && ok || { bad "batch"; cat "$tmp/batch.txt"; }
[ -s "$tmp/batch/mission/summary.json" ] && [ -s "$tmp/batch/alps/summary.json" ] && ok || bad "batch outputs"

# 4. Bad mission input: exit 2, FILE:LINE, nothing written under the output folder; a folder
# the run created is removed again, one that existed before is kept as it was.
printf 'imu:\n  file: [unclosed\n' > "$tmp/bad.yaml"
"$DGPOS" run "$tmp/bad.yaml" --out "$tmp/bad-out" 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "bad.yaml:" "$tmp/err" && ok || { bad "unreadable YAML rc=$rc"; cat "$tmp/err"; }
sed 's/^  file: imu.txt/  file: imu_missing.txt/' "$tmp/alps/mission.yaml" > "$tmp/alps/missing.yaml"
"$DGPOS" run "$tmp/alps/missing.yaml" --out "$tmp/miss-out" 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "imu_missing.txt" "$tmp/err" && ok || { bad "missing IMU rc=$rc"; cat "$tmp/err"; }
[ ! -e "$tmp/miss-out" ] && ok || bad "failed run left its new output folder behind: $(ls -A "$tmp/miss-out")"
# A folder that did not exist, two levels deep: both levels go again.
"$DGPOS" run "$tmp/alps/missing.yaml" --out "$tmp/new1/new2/" 2> /dev/null; rc=$?
[ $rc -eq 2 ] && [ ! -e "$tmp/new1" ] && ok || bad "failed run left new parent folders rc=$rc"
# A folder that existed (with a user file) stays, with the file, and gains nothing.
mkdir -p "$tmp/user-out" && echo keep > "$tmp/user-out/notes.txt"
"$DGPOS" run "$tmp/alps/missing.yaml" --out "$tmp/user-out" 2> /dev/null; rc=$?
[ $rc -eq 2 ] && [ "$(ls -A "$tmp/user-out")" = notes.txt ] && [ "$(cat "$tmp/user-out/notes.txt")" = keep ] && ok ||
  bad "failed run into an existing folder changed it rc=$rc: $(ls -A "$tmp/user-out")"
# An existing empty folder stays too.
mkdir -p "$tmp/empty-out"
"$DGPOS" run "$tmp/alps/missing.yaml" --out "$tmp/empty-out" 2> /dev/null
[ -d "$tmp/empty-out" ] && [ -z "$(ls -A "$tmp/empty-out")" ] && ok || bad "failed run removed or filled an existing empty folder"
head -c 2000000 "$tmp/alps/imu.txt" | head -c -7 > "$tmp/alps/imu_cut.txt"
sed 's/^  file: imu.txt/  file: imu_cut.txt/' "$tmp/alps/mission.yaml" > "$tmp/alps/cut.yaml"
"$DGPOS" run "$tmp/alps/cut.yaml" --out "$tmp/cut-out" 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -qE "imu_cut.txt:[0-9]+:" "$tmp/err" && ok || { bad "truncated IMU rc=$rc"; cat "$tmp/err"; }
[ ! -e "$tmp/cut-out" ] && ok || bad "failed run (bad IMU data) left its output folder"
printf 'mission: {name: x}\nimu: {file: imu.txt}\nunknown_key: 1\n' > "$tmp/alps/unk.yaml"
"$DGPOS" run "$tmp/alps/unk.yaml" --out "$tmp/unk-out" 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "unk.yaml:3" "$tmp/err" && ok || { bad "unknown key rc=$rc"; cat "$tmp/err"; }

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
