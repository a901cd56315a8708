#!/bin/bash
# FILO2's Italy instances (Valle-D-Aosta 20,000, Molise 50,000) at FILO2's published mean
# short-run time (rounded up), seeds 1-3, nrr-heuristic:
#  - one thread (RAYON_NUM_THREADS=1) started together with FILO2's short run on the other
#    core: records in 1thread/, FILO2's logs and solutions in filo2/;
#  - two threads alone: records in 2threads/.
# run.sh BIN FILO2_BIN OUT_DIR [SEEDS] [TWO_THREADS: yes|no]
BIN=${1:-target/release/nrr}; FILO=${2:-/tmp/filo2/filo2}
OUT=${3:-docs/results/italy-filo2}; SEEDS=${4:-"1 2 3"}; TWO=${5:-yes}
D=../shared/data/italy
mkdir -p $OUT/filo2
for seed in $SEEDS; do
  tail -n +2 ../shared/anchors/filo2-italy-short.csv | while IFS=, read inst n t rest; do
    budget=$(python3 -c "import math; print(math.ceil($t))")
    RAYON_NUM_THREADS=1 $BIN bench --instances $D/$inst.vrp --methods nrr-heuristic \
        --seeds $seed --budget $budget --out $OUT/1thread < /dev/null > /dev/null &
    /usr/bin/time -f "wall_s %e peak_rss_kib %M" $FILO $D/$inst.vrp --seed $seed \
        --outpath $OUT/filo2/ < /dev/null > $OUT/filo2/$inst-seed$seed.log 2>&1 &
    wait
    [ "$TWO" = yes ] && $BIN bench --instances $D/$inst.vrp --methods nrr-heuristic --seeds $seed \
        --budget $budget --out $OUT/2threads < /dev/null > /dev/null
  done
done
