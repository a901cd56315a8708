#!/bin/bash
# The 32 X instances with n >= 501 (those of ../shared/anchors/filo2-x-n501-short.csv) at 30 s,
# nrr-heuristic preset, seed 1, 2 threads, one run at a time: `x30.sh [BIN] [OUT]` from anywhere.
BIN=${1:-target/release/nrr}; OUT=${2:-docs/results/x-30s-radial}
cd "$(git rev-parse --show-toplevel)"
FILES=$(tail -n +2 ../shared/anchors/filo2-x-n501-short.csv | cut -d, -f1 | sed 's|^|../shared/data/cvrplib/X/|; s|$|.vrp|')
$BIN bench --instances $FILES --methods nrr-heuristic --seeds 1 --budget 30 --out $OUT
