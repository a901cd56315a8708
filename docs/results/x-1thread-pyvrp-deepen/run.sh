#!/bin/bash
# One thread each, 60 s, seed 1, on the five X instances of issue 14: nrr-heuristic
# (RAYON_NUM_THREADS=1) and PyVRP 0.14.1 started together, one per core. run.sh BIN OUT_DIR PYTHON
BIN=${1:-target/release/nrr}; OUT=${2:-docs/results/x-1thread-pyvrp-deepen}; PY=${3:-python3}
X=../shared/data/cvrplib/X
for i in X-n502-k39 X-n627-k43 X-n801-k40 X-n936-k151 X-n1001-k43; do
  RAYON_NUM_THREADS=1 $BIN solve $X/$i.vrp --method nrr-heuristic --seed 1 --time 60 --json \
      | python3 -c "import json,sys; r=json.load(sys.stdin); r.pop('config'); print(json.dumps(r))" >> $OUT/nrr.jsonl &
  $PY ../shared/tools/peers/run_peer.py --solver pyvrp --instance $X/$i.vrp --time 60 --seed 1 >> $OUT/pyvrp.jsonl &
  wait
done
