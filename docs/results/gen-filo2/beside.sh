#!/bin/bash
# One generated instance, FILO2's short run (100k core iterations, one thread) started together
# with nrr-heuristic on one thread (RAYON_NUM_THREADS=1), seed 1; nrr runs until FILO2 ends and
# is then stopped by SIGTERM (it writes its best solution, JSON summary and trajectory), so its
# cost at FILO2's wall second can be read from its trajectory.
# beside.sh NRR_BIN FILO2_BIN INSTANCE.vrp OUT_DIR
BIN=$1; FILO=$2; VRP=$3; OUT=$4
name=$(basename "$VRP" .vrp)
mkdir -p "$OUT"
RAYON_NUM_THREADS=1 /usr/bin/time -f "wall_s %e peak_rss_kib %M" "$BIN" solve "$VRP" --time 7200 \
    --seed 1 --json --trajectory "$OUT/$name-nrr-1thread.csv" --out "$OUT/$name-nrr-1thread.sol" \
    < /dev/null > "$OUT/$name-nrr-1thread.json" 2> "$OUT/$name-nrr-1thread.err" &
/usr/bin/time -f "wall_s %e peak_rss_kib %M" "$FILO" "$VRP" --seed 1 --outpath "$OUT/" \
    < /dev/null > "$OUT/$name-filo2.log" 2>&1
pkill -TERM -f "solve $VRP --time 7200"
wait
