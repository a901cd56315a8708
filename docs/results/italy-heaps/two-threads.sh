#!/bin/bash
# The two-thread runs of this folder, alone on the machine (as italy-filo2/run.sh's last step):
# two-threads.sh BIN [SEEDS]
BIN=${1:-target/release/nrr}; SEEDS=${2:-"1 2 3"}; D=../shared/data/italy
for seed in $SEEDS; do
  tail -n +2 ../shared/anchors/filo2-italy-short.csv | while IFS=, read inst n t rest; do
    budget=$(python3 -c "import math; print(math.ceil($t))")
    $BIN bench --instances $D/$inst.vrp --methods nrr-heuristic --seeds $seed \
        --budget $budget --out docs/results/italy-heaps/2threads < /dev/null > /dev/null
  done
done
