#!/bin/bash
# Issue 31's long runs on one thread: the five X instances of ../x-600s-deepen at 600 s,
# nrr-heuristic (its preset: annealed whole on one thread), seed 1, RAYON_NUM_THREADS=1, two
# runs at a time (one per core; X-n1001-k43 last, alone). Records: `nrr bench` in
# OUT_DIR/INSTANCE.
# run.sh BIN OUT_DIR
BIN=${1:-target/release/nrr}; OUT=${2:-docs/results/x-600s-1thread}
D=../shared/data/cvrplib/X
one() {
  RAYON_NUM_THREADS=1 $BIN bench --instances $D/$1.vrp --methods nrr-heuristic --seeds 1 \
      --budget 600 --out $OUT/$1 < /dev/null > /dev/null 2>&1
}
one X-n502-k39 & one X-n627-k43 & wait
one X-n801-k40 & one X-n936-k151 & wait
one X-n1001-k43
