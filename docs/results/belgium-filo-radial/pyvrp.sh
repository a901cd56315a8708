#!/bin/bash
# PyVRP 0.14.1 (one thread) on Belgium at FILO2's short-run times (rounded up), seed 1, one run
# at a time; PEERS as in ../shared/tools/peers/README.md. Flanders2 is killed by the kernel's OOM
# killer on a 24 GiB machine (24.4 GB resident: PyVRP's dense matrices for 30,001 nodes).
cd "$(git rev-parse --show-toplevel)"
D=../shared/data/cvrplib/Belgium
OUT=${1:-docs/results/belgium-filo-radial}
tail -n +2 ../shared/anchors/filo2-belgium-short.csv | while IFS=, read inst t rest; do
  "$PEERS/venv/bin/python" ../shared/tools/peers/run_peer.py --solver pyvrp --instance $D/$inst.vrp \
      --time $(python3 -c "import math; print(math.ceil($t))") --seed 1 --trajectory $OUT/pyvrp-trajectories.jsonl >> $OUT/pyvrp.jsonl
done
