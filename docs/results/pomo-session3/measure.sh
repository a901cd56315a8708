#!/bin/bash
# Final measurement pass for issue 5 (quiet machine: training stopped).
# Usage: docs/results/pomo-session3/measure.sh N50_PREFIX N100_PREFIX OUTDIR
set -u
M50=$1; M100=$2; OUT=$3; mkdir -p $OUT
cd "$(dirname "$0")/../../.."
ORT=$(ls training/.venv/lib/python3*/site-packages/onnxruntime/capi/libonnxruntime.so.1.31.1)
X=../shared/data/cvrplib/X
V=target/release/examples/pomo_vs_savings
export RAYON_NUM_THREADS=1
$V --n 50 --count 200 --backend onnxruntime --ort-lib $ORT --model $M50 --polish 4 --sisr 20,100,1500 > $OUT/val-n50-m50.txt 2>&1
$V --n 100 --count 200 --backend onnxruntime --ort-lib $ORT --model $M100 --polish 4 --sisr 20,100,1500 > $OUT/val-n100-m100.txt 2>&1
$V --n 100 --count 200 --backend onnxruntime --ort-lib $ORT --model $M50 > $OUT/val-n100-m50.txt 2>&1
for m in $M50 $M100; do for t in 100 50; do for p in 0 4; do
  echo "model $m target $t polish $p" >> $OUT/sg.txt
  target/release/examples/recreate_speed --backend onnxruntime --ort-lib $ORT --model $m --target $t --polish $p 2>&1 | tail -2 >> $OUT/sg.txt
done; done; done
unset RAYON_NUM_THREADS
for i in X-n502-k39 X-n1001-k43; do
  target/release/nrr solve $X/$i.vrp --method nrr-heuristic --time 60 --seed 1 --json --out $OUT/$i-heur.sol > $OUT/$i-heur.json
  for m in $M50 $M100; do b=$(basename $m)
    target/release/nrr solve $X/$i.vrp --method nrr --model $m --backend onnxruntime --ort-lib $ORT --time 60 --seed 1 --json --out $OUT/$i-nrr-$b.sol > $OUT/$i-nrr-$b.json
  done
  target/release/nrr solve $X/$i.vrp --method nrr --model $M100 --backend onnxruntime --ort-lib $ORT --pomo-starts 16 --pomo-polish 4 --time 60 --seed 1 --json --out $OUT/$i-nrr-ls.sol > $OUT/$i-nrr-ls.json
done
echo done > $OUT/DONE
