#!/bin/bash
# One thread against FILO2 on X (issue 31): for each instance, at FILO2's published mean
# short-run time rounded up,
#  - round A: nrr-heuristic with the whole-instance anneal (seed 1, RAYON_NUM_THREADS=1)
#    started together with FILO2's short run (seed 1) on the other core;
#  - round B: the preset before it (seed 1) beside the whole-instance anneal with seed 2,
#    one thread each.
# Records: whole/ (the anneal), base/ (before), FILO2's logs and solutions in filo2/.
# run.sh BIN FILO2_BIN OUT_DIR "INSTANCES..."
BIN=${1:-target/release/nrr}; FILO=${2:-/work/filo2/filo2}
OUT=${3:-docs/results/x-1thread-whole}; LIST=${4}
D=../shared/data/cvrplib/X
WHOLE="--set search.subgraphs.one_thread_whole_up_to=1000 --set search.recreate.whole_run_anneal=true"
BASE="--set search.recreate.whole_run_anneal=false"
mkdir -p $OUT/filo2
for inst in $LIST; do
  t=$(grep "^$inst," ../shared/anchors/filo2-x-n501-short.csv | cut -d, -f2)
  budget=$(python3 -c "import math; print(math.ceil($t))")
  RAYON_NUM_THREADS=1 $BIN bench --instances $D/$inst.vrp --methods nrr-heuristic --seeds 1 \
      --budget $budget --out $OUT/whole -- $WHOLE < /dev/null > /dev/null 2>&1 &
  /usr/bin/time -f "wall_s %e peak_rss_kib %M" $FILO $D/$inst.vrp --seed 1 \
      --outpath $OUT/filo2/ < /dev/null > $OUT/filo2/$inst-seed1.log 2>&1 &
  wait
  RAYON_NUM_THREADS=1 $BIN bench --instances $D/$inst.vrp --methods nrr-heuristic --seeds 1 \
      --budget $budget --out $OUT/base -- $BASE < /dev/null > /dev/null 2>&1 &
  RAYON_NUM_THREADS=1 $BIN bench --instances $D/$inst.vrp --methods nrr-heuristic --seeds 2 \
      --budget $budget --out $OUT/whole -- $WHOLE < /dev/null > /dev/null 2>&1 &
  wait
done
