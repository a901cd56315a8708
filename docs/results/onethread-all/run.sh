#!/bin/bash
# One thread against FILO2 on every X instance with n >= 501 and every Belgium instance
# (issue 31): for each instance, at FILO2's published mean short-run time rounded up,
# nrr-heuristic (its preset, seed S, RAYON_NUM_THREADS=1) started together with FILO2's short
# run (seed S) on the other core. Records: nrr/ (`nrr bench`), FILO2's logs and solutions in
# filo2/. The 12 X instances of ../x-1thread-whole (same preset, its whole/ seed 1) are not rerun.
# run.sh BIN FILO2_BIN OUT_DIR SET SEED "INSTANCES..."   (SET: X or Belgium)
BIN=${1:-target/release/nrr}; FILO=${2:-/work/filo2/filo2}
OUT=${3:-docs/results/onethread-all}; SET=$4; SEED=${5:-1}; LIST=$6
case $SET in
  X) D=../shared/data/cvrplib/X; ANCHOR=../shared/anchors/filo2-x-n501-short.csv ;;
  Belgium) D=../shared/data/cvrplib/Belgium; ANCHOR=../shared/anchors/filo2-belgium-short.csv ;;
  *) echo "SET must be X or Belgium" >&2; exit 2 ;;
esac
mkdir -p $OUT/filo2
for inst in $LIST; do
  t=$(grep "^$inst," $ANCHOR | cut -d, -f2)
  budget=$(python3 -c "import math; print(math.ceil($t))")
  RAYON_NUM_THREADS=1 $BIN bench --instances $D/$inst.vrp --methods nrr-heuristic \
      --seeds $SEED --budget $budget --out $OUT/nrr < /dev/null > /dev/null 2>&1 &
  /usr/bin/time -f "wall_s %e peak_rss_kib %M" $FILO $D/$inst.vrp --seed $SEED \
      --outpath $OUT/filo2/ < /dev/null > $OUT/filo2/$inst-seed$SEED.log 2>&1 &
  wait
done
