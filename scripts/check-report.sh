#!/usr/bin/env bash
# Renders a dgpos report.html (or compare.html) in headless Chromium (Debian's chromium) and fails on a console
# error, a JavaScript exception or an empty chart: the report writes its own verdict into
# #dgpos-status after drawing every chart. Usage: scripts/check-report.sh REPORT.html
set -euo pipefail
f=$(readlink -f "$1")
chrome=$(command -v chromium || command -v chromium-browser || true)
[ -n "$chrome" ] || { echo "check-report: chromium not installed"; exit 1; }
prof=$(mktemp -d); trap 'rm -rf "$prof"' EXIT
dom=$(timeout 120 "$chrome" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync --user-data-dir="$prof" \
  --virtual-time-budget=10000 --enable-logging=stderr --v=0 --dump-dom "file://$f" 2>"$prof/log")
status=$(printf '%s' "$dom" | grep -o '<div id="dgpos-status"[^>]*>[^<]*' | sed 's/.*>//')
echo "check-report: $status"
if grep -E 'CONSOLE\(|Uncaught' "$prof/log" | grep -vi 'favicon' ; then echo "check-report: console errors above"; exit 1; fi
case "$status" in OK*) ;; *) echo "check-report: FAIL"; exit 1;; esac
# A document must draw something: dygraphs charts or SVG plots (compare.html has only SVG bars).
case "$status" in *"charts=0 "*"plots=0 "*) echo "check-report: no charts"; exit 1;; esac
