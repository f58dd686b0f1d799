#!/usr/bin/env bash
# Attitude-based camera-delay calibration on the default simulated mission at 200 Hz (true
# delay 0, calm straight strips, residual gyro dither in the attitude): it used to report
# 75.9 ms (sigma 1.3 ms) and put +-4.6 m along-track errors into the EO. Now the scan says the
# delay is not observable from the attitude (warning + summary.json figures), keeps the
# nominal camera.yaml delay, and the EO is at the trajectory's accuracy. ~30 s.
set -u
DGPOS=${DGPOS:?}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok() { pass=$((pass+1)); }
bad() { echo "FAIL: $*"; fail=$((fail+1)); }
py=/usr/bin/python3

"$DGPOS" simulate -q --set imu.rate_hz=200 --out "$tmp/M" > "$tmp/sim.txt" 2>&1 && ok || { bad "simulate"; cat "$tmp/sim.txt"; }
"$DGPOS" run -q --no-report "$tmp/M/mission.yaml" --out "$tmp/O" > "$tmp/run.txt" 2> "$tmp/err.txt" && ok ||
  { bad "run"; cat "$tmp/run.txt" "$tmp/err.txt"; }
grep -q "warning: calibrate: the camera delay is not observable from the attitude" "$tmp/err.txt" && ok ||
  { bad "no unobservable-delay warning on stderr"; cat "$tmp/err.txt"; }
$py - "$tmp/O/summary.json" "$tmp/O/calib.json" <<'PY' && ok || bad "delay calibration figures"
import json, sys
st = {s["name"]: s["figures"] for s in json.load(open(sys.argv[1]))["stages"]}
c, eo = st["calibrate"], st["eo"]
cal = json.load(open(sys.argv[2]))
checks = [("delay_attitude_observable is false", c["delay_attitude_observable"] is False),
          ("a reason is given", len(c.get("delay_attitude_warning", "")) > 10),
          ("attitude sigma > 5 ms", c["delay_attitude_sigma_ms"] > 5.0),
          ("nominal delay 0 kept", c["delay_ms"] == 0.0),
          ("calib.json says so", cal["delay_attitude_observable"] is False and cal["delay_s"] == 0.0),
          ("EO east RMS < 0.2 m (was 4.55 m)", eo["vs_reference"]["east_m"]["rms"] < 0.2)]
bad = [n for n, v in checks if not v]
print("delay_attitude %.1f +- %.1f ms, used %.1f ms, EO east RMS %.3f m" %
      (c["delay_attitude_ms"], c["delay_attitude_sigma_ms"], c["delay_ms"], eo["vs_reference"]["east_m"]["rms"]))
if bad: print("failed:", bad); sys.exit(1)
PY
# The positions method still estimates the delay (~0) on the same mission.
"$DGPOS" run -q --no-report "$tmp/M/mission.yaml" --out "$tmp/P" --set processing.delay_from=positions > /dev/null 2>&1 && ok || bad "run positions"
$py - "$tmp/P/summary.json" <<'PY' && ok || bad "positions delay"
import json, sys
c = {s["name"]: s["figures"] for s in json.load(open(sys.argv[1]))["stages"]}["calibrate"]
print("delay from positions %.2f ms" % c["delay_ms"])
sys.exit(0 if abs(c["delay_ms"]) < 2.0 else 1)
PY
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
