#!/bin/bash
# pairs.sh SEED OUT "INSTANCES": preset and FewerRoutes(0.02) side by side, one thread each,
# budget = FILO2's published short-run time rounded up. Binary /work/nrr-76c.
S=$1; OUT=$2; LIST=$3; BIN=/work/nrr-76c
for inst in $LIST; do
  case $inst in X-*) D=/work/shared/data/cvrplib/X; A=/work/shared/anchors/filo2-x-n501-short.csv;;
                *) D=/work/shared/data/cvrplib/Belgium; A=/work/shared/anchors/filo2-belgium-short.csv;; esac
  t=$(grep "^$inst," $A | cut -d, -f2); b=$(python3 -c "import math; print(math.ceil($t))")
  RAYON_NUM_THREADS=1 $BIN bench --instances $D/$inst.vrp --methods nrr-heuristic --seeds $S --budget $b --out $OUT/preset < /dev/null > /dev/null 2>&1 &
  RAYON_NUM_THREADS=1 $BIN bench --instances $D/$inst.vrp --methods nrr-heuristic --seeds $S --budget $b --out $OUT/fewer -- --set init.fewer_routes.max_increase=0.02 < /dev/null > /dev/null 2>&1 &
  wait
  echo "$inst done $(date +%T)"
done
