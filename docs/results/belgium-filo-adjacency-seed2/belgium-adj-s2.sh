#!/bin/bash
# the five long-tour Belgium instances at FILO2's short-run times, adjacency SGs, seed 2, 2 threads
. /work/exp/adj-args.sh
OUT=${1:-/work/exp/belgium-filo-adj-s2}
cd /work/main
B=../shared/data/cvrplib/Belgium
grep -E "^(Leuven2|Antwerp2|Ghent2|Brussels2|Flanders2)," ../shared/anchors/filo2-belgium-short.csv | while IFS=, read inst t rest; do
  target/release/nrr bench --instances $B/$inst.vrp --methods nrr-heuristic --seeds 2 \
      --budget $(python3 -c "import math; print(math.ceil($t))") --out $OUT -- $ADJ
done
