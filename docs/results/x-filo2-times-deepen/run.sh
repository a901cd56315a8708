#!/bin/bash
# The 32 X instances with n >= 501 at FILO2's mean short-run time (rounded up), nrr-heuristic,
# 2 threads, one instance per call: run.sh BIN OUT_DIR [SEED]
BIN=${1:-target/release/nrr}; OUT=${2:-docs/results/x-filo2-times-deepen}; SEED=${3:-1}
X=../shared/data/cvrplib/X
tail -n +2 ../shared/anchors/filo2-x-n501-short.csv | while IFS=, read inst t rest; do
  $BIN bench --instances $X/$inst.vrp --methods nrr-heuristic --seeds $SEED \
      --budget $(python3 -c "import math; print(math.ceil($t))") --out $OUT
done
