#!/bin/bash
# The five X instances of issue 14 at 60 s, nrr-heuristic, seed 1, 2 threads: run.sh BIN OUT_DIR
BIN=${1:-target/release/nrr}; OUT=${2:-docs/results/x-60s-deepen}
X=../shared/data/cvrplib/X
for i in X-n502-k39 X-n627-k43 X-n801-k40 X-n936-k151 X-n1001-k43; do
  $BIN bench --instances $X/$i.vrp --methods nrr-heuristic --seeds 1 --budget 60 --out $OUT
done
