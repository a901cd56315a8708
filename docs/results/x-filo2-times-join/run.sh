#!/bin/bash
# The six X instances of issue 31's table at FILO2's mean short-run time (rounded up),
# nrr-heuristic, 2 threads, seed 1: the regression check of the start built beside its
# alternative (compare with ../x-filo2-times-deepen, seeds 1-3). run.sh BIN OUT_DIR [SEED]
BIN=${1:-target/release/nrr}; OUT=${2:-docs/results/x-filo2-times-join}; SEED=${3:-1}
X=../shared/data/cvrplib/X
for inst in X-n513-k21 X-n573-k30 X-n716-k35 X-n749-k98 X-n895-k37 X-n1001-k43; do
  t=$(grep "^$inst," ../shared/anchors/filo2-x-n501-short.csv | cut -d, -f2)
  $BIN bench --instances $X/$inst.vrp --methods nrr-heuristic --seeds $SEED \
      --budget $(python3 -c "import math; print(math.ceil($t))") --out $OUT < /dev/null
done
