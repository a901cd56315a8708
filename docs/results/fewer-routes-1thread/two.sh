#!/bin/bash
# 2 threads: preset (76c5fd1) then FewerRoutes preset (/work/nrr-fr), seed 1, FILO2's times
B=/work/shared/data/cvrplib/Belgium; A=/work/shared/anchors/filo2-belgium-short.csv
for inst in Ghent2 Brussels2 Flanders2 Antwerp2 Leuven1; do
  t=$(grep "^$inst," $A | cut -d, -f2); b=$(python3 -c "import math; print(math.ceil($t))")
  /work/nrr-76c bench --instances $B/$inst.vrp --methods nrr-heuristic --seeds 1 --budget $b --out t2/preset < /dev/null > /dev/null 2>&1
  /work/nrr-fr bench --instances $B/$inst.vrp --methods nrr-heuristic --seeds 1 --budget $b --out t2/fewer < /dev/null > /dev/null 2>&1
  echo "$inst done $(date +%T)"
done
# one thread, pairs: the new preset against 76c5fd1, seeds 2-3
for s in 2 3; do for inst in Ghent2 Brussels2 Flanders2; do
  [ $inst = Ghent2 ] && [ $s = 2 ] && continue
  t=$(grep "^$inst," $A | cut -d, -f2); b=$(python3 -c "import math; print(math.ceil($t))")
  RAYON_NUM_THREADS=1 /work/nrr-76c bench --instances $B/$inst.vrp --methods nrr-heuristic --seeds $s --budget $b --out s23/preset < /dev/null > /dev/null 2>&1 &
  RAYON_NUM_THREADS=1 /work/nrr-fr bench --instances $B/$inst.vrp --methods nrr-heuristic --seeds $s --budget $b --out s23/fewer < /dev/null > /dev/null 2>&1 &
  wait; echo "$inst s$s done $(date +%T)"
done; done
