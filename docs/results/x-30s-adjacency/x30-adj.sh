#!/bin/bash
# the 32 X instances with n >= 501 at 30 s, nrr-heuristic with adjacency SGs, seed 1, 2 threads
. /work/exp/adj-args.sh
cd /work/main
X=../shared/data/cvrplib/X
FILES=$(python3 -c "
import json
print(' '.join(json.loads(l)['path'] for l in open('docs/results/x-30s-run-cooling/runs.jsonl')))")
target/release/nrr bench --instances $FILES --methods nrr-heuristic --seeds 1 --budget 30 --out ${1:-/work/exp/x-30s-adj} -- $ADJ
