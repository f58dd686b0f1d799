#!/usr/bin/env bash
# Scale evidence for `dgpos run` (issue 8 item 8, docs/pipeline.md "Scale"): simulate missions
# of growing length at one IMU rate by repeating the strip pattern (strips.repeat), process each
# with /usr/bin/time -v and print IMU epochs, stage times, wall time and peak RSS.
#   scripts/measure-scale.sh DGPOS WORKDIR RATE_HZ REPEAT [REPEAT ...]
# Uses both cores for minutes per mission; writes ~0.6 GB per hour of 200-Hz data into WORKDIR.
set -eu
DGPOS=$1; W=$2; RATE=$3; shift 3
mkdir -p "$W"
printf '| strips.repeat | flight | IMU epochs | read | prefilter | gnss | integrate | write | total wall | CPU (user+sys) | max RSS | RSS per epoch |\n'
printf '|---|---|---|---|---|---|---|---|---|---|---|---|\n'
for R in "$@"; do
  M="$W/m$R"; O="$W/o$R"
  rm -rf "$M" "$O"
  "$DGPOS" simulate -q --set imu.rate_hz="$RATE" --set strips.repeat="$R" --out "$M" > /dev/null
  /usr/bin/time -v "$DGPOS" run -q --no-report "$M/mission.yaml" --out "$O" > "$W/run$R.txt" 2> "$W/time$R.txt"
  /usr/bin/python3 - "$O/summary.json" "$W/time$R.txt" "$R" <<'PY'
import json, re, sys
s = json.load(open(sys.argv[1])); tv = open(sys.argv[2]).read()
st = {x["name"]: x for x in s["stages"]}
n = st["read"]["figures"]["imu_samples"]; span = st["read"]["figures"]["imu_span_s"]
rss_kb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", tv).group(1))
m = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (?:(\d+):)?(\d+):([\d.]+)", tv)
wall = int(m.group(1) or 0) * 3600 + int(m.group(2)) * 60 + float(m.group(3))
cpu = sum(float(re.search(k + r" time \(seconds\): ([\d.]+)", tv).group(1)) for k in ("User", "System"))
sec = lambda k: "%.2f s" % st[k]["seconds"] if k in st else "-"
print("| %s | %.2f h | %d | %s | %s | %s | %s | %s | %.1f s | %.1f s | %.0f MB | %.2f kB |" % (
    sys.argv[3], span / 3600, n, sec("read"), sec("prefilter"), sec("gnss"), sec("integrate"),
    sec("write-trajectory"), wall, cpu, rss_kb / 1024, rss_kb * 1.024 / n))
PY
  rm -rf "$M" "$O"
done
