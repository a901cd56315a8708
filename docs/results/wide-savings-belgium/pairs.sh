#!/bin/bash
# The four Belgium instances whose nrr-heuristic start the long-list savings changes, one
# thread each, the preset before (OLD binary) and after (NEW) started together on the two
# cores, seed 1, budget = FILO2's published mean short-run time rounded up.
# pairs.sh OLD NEW OUT_DIR
OLD=$1; NEW=$2; OUT=${3:-docs/results/wide-savings-belgium}
for inst in Antwerp1 Brussels1 Flanders1 Ghent1; do
  t=$(grep "^$inst," ../shared/anchors/filo2-belgium-short.csv | cut -d, -f2)
  b=$(python3 -c "import math; print(math.ceil($t))")
  for which in old new; do
    bin=$OLD; [ $which = new ] && bin=$NEW
    RAYON_NUM_THREADS=1 $bin bench --instances ../shared/data/cvrplib/Belgium/$inst.vrp \
      --methods nrr-heuristic --seeds 1 --budget $b --out $OUT/$which < /dev/null > /dev/null &
  done
  wait
done
