#!/usr/bin/env bash
# A run killed with SIGKILL mid-way keeps its gauges and snapshots up to then, and
# `ignis run DECK --restart DIR` continues it to files equal, byte for byte, to those of the
# same run never stopped (all but log.txt and summary.json, which hold wall times).
# Usage: restart_after_kill.sh IGNIS_BINARY SOURCE_DIR [DECK KEY=VALUE ...]
# (DECK relative to SOURCE_DIR, with its own settings instead of the 1D inert run's)
set -euo pipefail
ignis=$1
deck=$2/examples/1d/flyer_inert.toml
sets=(--set resolution.d_over_dx=80 --set time.end_us=0.4 --set output.snapshot_interval_us=0.02)
if [ $# -ge 3 ]; then
  deck=$2/$3
  sets=()
  for kv in "${@:4}"; do sets+=(--set "$kv"); done
fi
sets+=(--set threads=1 --set output.checkpoint_interval_s=0.2)
work=$(mktemp -d /tmp/ignis_restart_kill.XXXXXX)
trap 'rm -rf "$work"' EXIT

"$ignis" run "$deck" --out "$work/whole" "${sets[@]}" 2>/dev/null >/dev/null

"$ignis" run "$deck" --out "$work/cut" "${sets[@]}" 2>/dev/null >/dev/null &
pid=$!
for _ in $(seq 1 30000); do  # up to 300 s on a loaded machine
  [ -f "$work/cut/checkpoint.bin" ] && break
  sleep 0.01
done
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null && { echo "FAIL: the run ended before it was killed"; exit 1; }
[ -f "$work/cut/summary.json" ] && { echo "FAIL: a killed run has a summary"; exit 1; }
rows=$(($(wc -l < "$work/cut/gauges.csv") - 1))
echo "killed: $rows gauge rows and $(ls "$work/cut/snapshots" | grep -c '\.h5$') snapshots kept"
[ "$rows" -gt 0 ] || { echo "FAIL: no gauge rows kept"; exit 1; }

"$ignis" run "$deck" --restart "$work/cut" "${sets[@]}" 2>/dev/null >/dev/null
grep -q '"exit": "ok"' "$work/cut/summary.json" || { echo "FAIL: the restart did not end ok"; exit 1; }
bash "$(dirname "$0")/same_run_files.sh" "$work/whole" "$work/cut" 10 && echo "restart: files equal to the uninterrupted run's"
