#!/bin/bash
# Belgium at FILO2's short-run times, nrr-heuristic with adjacency SGs, seed 1, 2 threads
. /work/exp/adj-args.sh
BIN=${1:-/work/main/target/release/nrr}; OUT=${2:-/work/exp/belgium-filo-adj}
cd /work/main
B=../shared/data/cvrplib/Belgium
tail -n +2 ../shared/anchors/filo2-belgium-short.csv | while IFS=, read inst t rest; do
  $BIN bench --instances $B/$inst.vrp --methods nrr-heuristic --seeds 1 \
      --budget $(python3 -c "import math; print(math.ceil($t))") --out $OUT -- $ADJ
done
