#!/bin/bash
# Measurement pass of session 4 (quiet machine: training stopped).
# Usage: docs/results/pomo-session4/measure.sh OLD_N100_PREFIX NEW_N100_PREFIX N50_PREFIX OUTDIR
#   OLD_N100_PREFIX: the session-3 models/pomo-n100 (kept aside before re-exporting)
set -u
OLD=$1; NEW=$2; M50=$3; OUT=$4; mkdir -p $OUT
cd "$(dirname "$0")/../../.."
ORT=$(ls training/.venv/lib/python3*/site-packages/onnxruntime/capi/libonnxruntime.so.1.31.1)
X=../shared/data/cvrplib/X
B="--backend onnxruntime --ort-lib $ORT"
export RAYON_NUM_THREADS=1
# generated whole instances (Rust generator, 200 mixed), % better than savings
target/release/examples/pomo_vs_savings --n 50 --count 200 $B --model $M50 --polish 4 > $OUT/val-n50-m50.txt 2>&1
target/release/examples/pomo_vs_savings --n 100 --count 200 $B --model $NEW > $OUT/val-n100-new.txt 2>&1
# sub-graphs of real instances: best rollout / the SG's savings tours
for i in X-n502-k39 X-n513-k21 X-n561-k42 X-n627-k43 X-n801-k40 X-n1001-k43; do
  for m in $OLD $NEW; do
    echo "instance $i model $m" >> $OUT/sg.txt
    target/release/examples/recreate_speed $B --model $m --target 100 --reps 1 $X/$i.vrp 2>&1 | tail -2 >> $OUT/sg.txt
  done
done
unset RAYON_NUM_THREADS
for i in X-n502-k39 X-n1001-k43; do
  target/release/nrr solve $X/$i.vrp --method nrr-heuristic --time 60 --seed 1 --json --out $OUT/$i-heur.sol > $OUT/$i-heur.json
  for m in $OLD $NEW; do b=$(basename $(dirname $m))-$(basename $m)
    target/release/nrr solve $X/$i.vrp --method nrr --model $m $B --time 60 --seed 1 --json --out $OUT/$i-nrr-$b.sol > $OUT/$i-nrr-$b.json
  done
  target/release/nrr solve $X/$i.vrp --method nrr --model $NEW $B --pomo-starts 16 --pomo-polish 4 --time 60 --seed 1 --json --out $OUT/$i-nrr-ls.sol > $OUT/$i-nrr-ls.json
done
echo done > $OUT/DONE
