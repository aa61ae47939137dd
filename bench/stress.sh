#!/usr/bin/env bash
# Stress the run directory as a careless user and a hostile machine would: a full disk
# (a small tmpfs, where the machine lets root mount one), kills, signals, reused
# directories, huge and broken decks, resolutions no machine holds, degenerate sweeps.
# Each case prints its outcome; the script exits non-zero if any case ends otherwise than
# expected. Usage: bench/stress.sh [BUILD_DIR]   (default build/)
set -uo pipefail
cd "$(dirname "$0")/.."
ignis=${1:-build}/ignis
deck=examples/1d/flyer_inert.toml
work=$(mktemp -d /tmp/ignis_stress.XXXXXX)
mnt=$work/full
cleanup() { mountpoint -q "$mnt" && umount "$mnt"; rm -rf "$work"; }
trap cleanup EXIT
fails=0
small=(--set resolution.d_over_dx=20 --set time.end_us=0.2 --set threads=1)

# case NAME EXPECTED_RC GOT_RC NOTE
report() {
  local verdict=PASS
  [ "$2" = "$3" ] || { verdict=FAIL; fails=$((fails + 1)); }
  printf '%-4s %-44s exit %-3s (expected %s)  %s\n' "$verdict" "$1" "$3" "$2" "$4"
}
last_line() { tail -n 1 "$1" 2>/dev/null | cut -c1-150; }
# The snapshots of a run directory all open (h5dump reads each one's header) and
# series.xmf names only files that exist.
snapshots_ok() {
  local d=$1/snapshots f
  [ -d "$d" ] || { echo "no snapshots"; return 0; }
  for f in "$d"/*.h5; do [ -e "$f" ] || continue; h5dump -H "$f" >/dev/null 2>&1 || { echo "BROKEN $f"; return 1; }; done
  if [ -f "$d/series.xmf" ]; then
    for f in $(grep -o '[0-9]*\.h5:/position' "$d/series.xmf" | cut -d: -f1); do
      [ -f "$d/$f" ] || { echo "series.xmf names a missing $f"; return 1; }
    done
  fi
  echo "$(ls "$d" | grep -c '\.h5$') snapshots readable, $(ls "$d" | grep -c '\.tmp$') .tmp"
}

# 1. A full disk.
mkdir -p "$mnt"
if mount -t tmpfs -o size=2m tmpfs "$mnt" 2>/dev/null; then
  head -c 1400000 /dev/zero > "$mnt/filler"
  "$ignis" run $deck --out "$mnt/r1" 2>"$work/err1" >/dev/null; rc=$?
  report "disk full: refused up front" 3 $rc "$(last_line "$work/err1")"
  "$ignis" run $deck --out "$mnt/r2" --force 2>"$work/err2" >/dev/null; rc=$?
  report "disk full mid-run (--force)" 2 $rc "$(grep -o 'output failed[^"]*' "$work/err2" | head -1 | cut -c1-110)"
  echo "     directory: $(snapshots_ok "$mnt/r2"); summary: $(grep -o '"exit": "[^"]\{0,60\}' "$mnt/r2/summary.json" 2>/dev/null || echo none)"
  snapshots_ok "$mnt/r2" >/dev/null || { fails=$((fails + 1)); echo "FAIL the directory is not consistent"; }
  umount "$mnt"
else
  echo "SKIP disk full: cannot mount a tmpfs here (not root?)"
fi

# 2. kill -9 mid-run, then --restart.
"$ignis" run $deck --out "$work/k" --set resolution.d_over_dx=80 --set output.checkpoint_interval_s=0.3 \
  --set threads=1 2>/dev/null >/dev/null &
pid=$!
for _ in $(seq 1 3000); do [ -f "$work/k/checkpoint.bin" ] && break; sleep 0.01; done
sleep 0.2; kill -9 $pid; wait $pid 2>/dev/null; rc=$?
report "kill -9 mid-run" 137 $rc "gauge rows kept: $(($(wc -l < "$work/k/gauges.csv") - 1)); $(snapshots_ok "$work/k")"
"$ignis" run $deck --restart "$work/k" --set resolution.d_over_dx=80 --set output.checkpoint_interval_s=0.3 \
  --set threads=1 2>/dev/null >/dev/null; rc=$?
report "--restart after kill -9" 0 $rc "$(grep -o '"exit": "[^"]*"' "$work/k/summary.json")"

# 3. SIGTERM and SIGINT end a run cleanly.
for sig in TERM INT; do
  "$ignis" run $deck --out "$work/s$sig" --set resolution.d_over_dx=80 --set threads=1 2>/dev/null >/dev/null &
  pid=$!
  for _ in $(seq 1 3000); do [ -f "$work/s$sig/snapshots/0001.h5" ] && break; sleep 0.01; done
  kill -$sig $pid; wait $pid; rc=$?
  report "SIG$sig mid-run" 2 $rc "$(grep -o '"exit": "[^"]*"' "$work/s$sig/summary.json"); checkpoint $( [ -f "$work/s$sig/checkpoint.bin" ] && echo kept || echo MISSING)"
done

# 4. A directory that holds another run.
"$ignis" run $deck --out "$work/reuse" "${small[@]}" >/dev/null 2>&1
"$ignis" run $deck --out "$work/reuse" "${small[@]}" 2>"$work/err4" >/dev/null; rc=$?
report "--out into another run's directory" 64 $rc "$(last_line "$work/err4")"
"$ignis" run $deck --out "$work/reuse" --overwrite "${small[@]}" >/dev/null 2>&1; rc=$?
report "the same with --overwrite" 0 $rc ""
mkdir -p "$work/mine" && echo precious > "$work/mine/notes.txt"
"$ignis" run $deck --out "$work/mine" --overwrite "${small[@]}" 2>"$work/err4b" >/dev/null; rc=$?
report "--overwrite of a directory that is no run" 64 $rc "$(last_line "$work/err4b")"

# 5. Decks: 4 MB of garbage, a resolution no machine holds, a flood of gauge samples.
head -c 4000000 /dev/urandom | base64 > "$work/garbage.toml"
"$ignis" run "$work/garbage.toml" --out "$work/g" 2>"$work/err5" >/dev/null; rc=$?
report "4 MB garbage deck" 64 $rc "message: $(wc -c < "$work/err5") bytes"
start=$(date +%s.%N)
"$ignis" info $deck --set resolution.d_over_dx=1000000 >"$work/info" 2>&1; rc=$?
report "info at d/dx = 1e6" 0 $rc "$(grep memory "$work/info") in $(echo "$(date +%s.%N) - $start" | bc | cut -c1-4) s"
"$ignis" run $deck --out "$work/huge" --set resolution.d_over_dx=1000000 2>"$work/err6" >/dev/null; rc=$?
report "run at d/dx = 1e6" 3 $rc "$(last_line "$work/err6" | cut -c1-120)"
"$ignis" run $deck --out "$work/flood" --set gauges.interval_ns=1e-9 2>"$work/err7" >/dev/null; rc=$?
report "gauges.interval_ns = 1e-9" 3 $rc "$(last_line "$work/err7" | cut -c1-120)"

# 6. Usage.
"$ignis" run --bogus 2>/dev/null >/dev/null; rc=$?
report "unknown option" 64 $rc ""
"$ignis" run --set resolution.d_over_dx=10 $deck --out "$work/setfirst" --set time.end_us=0.01 >/dev/null 2>&1; rc=$?
report "--set before the deck" 0 $rc ""

# 7. Sweeps.
"$ignis" sweep $deck --vary flyer.velocity_km_s=2:nan:0.1 --out "$work/sw1" >/dev/null 2>&1; rc=$?
report "sweep --vary with nan" 64 $rc ""
"$ignis" sweep examples/1d/flyer_reactive.toml --critical flyer.velocity_km_s=1:3 --tol 1e-300 \
  --out "$work/sw2" >/dev/null 2>&1; rc=$?
report "sweep --critical --tol 1e-300" 64 $rc ""
"$ignis" sweep $deck --vary flyer.velocity_km_s=2:2.0000000001:0.00000000005 --out "$work/sw3" \
  --set resolution.d_over_dx=5 --set time.end_us=0.01 --set output.snapshots=false >/dev/null 2>&1; rc=$?
report "sweep of values 5e-11 apart" 0 $rc "case directories: $(ls -d "$work"/sw3/*/ 2>/dev/null | wc -l)"

sweep_sets=(--set resolution.d_over_dx=80 --set output.snapshots=false --set threads=1 --jobs 2)
"$ignis" sweep $deck --vary flyer.velocity_km_s=2:2.4:0.1 --out "$work/sw4" "${sweep_sets[@]}" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 3000); do [ -n "$(ls "$work"/sw4/case-*/log.txt 2>/dev/null)" ] && break; sleep 0.01; done
sleep 0.5; kill -TERM $pid; wait $pid; rc=$?
sleep 0.2
report "SIGTERM to a sweep" 2 $rc "sweep.csv rows: $(($(wc -l < "$work/sw4/sweep.csv" 2>/dev/null || echo 1) - 1)); cases still running: $(pgrep -f "$work/sw4/case" | wc -l)"
"$ignis" sweep $deck --vary flyer.velocity_km_s=2:2.4:0.1 --out "$work/sw4" "${sweep_sets[@]}" >"$work/out8" 2>&1; rc=$?
report "the same sweep again: resumes" 0 $rc "$(tail -n 1 "$work/out8" | cut -c1-100)"
"$ignis" sweep $deck --vary flyer.velocity_km_s=2:2.4:0.1 --out "$work/sw5" "${sweep_sets[@]}" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 3000); do [ -n "$(ls "$work"/sw5/case-*/log.txt 2>/dev/null)" ] && break; sleep 0.01; done
kill -9 $pid; wait $pid 2>/dev/null; rc=$?
sleep 0.5
report "kill -9 of a sweep: its cases end too" 137 $rc "cases still running: $(pgrep -f "$work/sw5/case" | wc -l)"

echo "stress: $fails case(s) not as expected"
exit $((fails > 0))
