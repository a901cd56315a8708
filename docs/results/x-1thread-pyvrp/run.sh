#!/bin/bash
# one thread each, 60 s, seed 1: nrr-heuristic (RAYON_NUM_THREADS=1) then PyVRP 0.14.1, one after the other
X=/work/shared/data/cvrplib/X
for i in X-n502-k39 X-n627-k43 X-n801-k40 X-n936-k151 X-n1001-k43; do
  RAYON_NUM_THREADS=1 /work/exp/run.sh t1 $X/$i.vrp 60 --set search.recreate.run_cooling=0.1
  /work/peers/venv/bin/python /work/shared/tools/peers/run_peer.py --solver pyvrp --instance $X/$i.vrp --time 60 --seed 1
done
