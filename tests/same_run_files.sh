#!/usr/bin/env bash
# Whether a restarted run directory holds the files of the uninterrupted one, byte for byte
# (all but log.txt and summary.json, which hold wall times), at least MIN of them, and no
# checkpoint left. Prints what differs, then the count compared.
# Usage: same_run_files.sh WHOLE_DIR RESTARTED_DIR MIN
whole=$1 cut=$2 min=$3
status=0
compared=0
while IFS= read -r f; do
  case "$f" in log.txt | summary.json) continue ;; esac
  compared=$((compared + 1))
  cmp -s "$whole/$f" "$cut/$f" || { echo "FAIL: $f differs"; status=1; }
done < <(cd "$whole" && find . -type f | sed 's|^\./||' | sort)
[ "$compared" -gt "$min" ] || { echo "FAIL: only $compared files compared"; status=1; }
ls "$cut"/checkpoint* >/dev/null 2>&1 && { echo "FAIL: checkpoint left after a complete run"; status=1; }
echo "$compared files compared"
exit $status
