#!/bin/bash
# Belgium at FILO2's short-run times (mean_time_s rounded up), nrr-heuristic preset, seeds 1-3
# (seed-major order), 2 threads, one run at a time.
BIN=${1:-target/release/nrr}; OUT=${2:-docs/results/belgium-filo-radial}
cd "$(git rev-parse --show-toplevel)"
B=../shared/data/cvrplib/Belgium
for seed in ${SEEDS:-1 2 3}; do
  tail -n +2 ../shared/anchors/filo2-belgium-short.csv | while IFS=, read inst t rest; do
    $BIN bench --instances $B/$inst.vrp --methods nrr-heuristic --seeds $seed \
        --budget $(python3 -c "import math; print(math.ceil($t))") --out $OUT
  done
done
