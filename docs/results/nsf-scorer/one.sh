#!/bin/bash
# one.sh INSTANCE SCORER SEED BUDGET OUTDIR : one nrr solve run, JSON line appended to OUTDIR/runs.jsonl
inst=$1; scorer=$2; seed=$3; budget=$4; out=$5
B=/work/shared/data/cvrplib/Belgium; X=/work/shared/data/cvrplib/X
f=$B/$inst.vrp; [ -f $f ] || f=$X/$inst.vrp
SC="--scorer $scorer"; [ "$scorer" = nsf-x1 ] && SC="--scorer nsf --nsf-exploration 1"
line=$(RAYON_NUM_THREADS=${THREADS:-1} /work/main/target/release/nrr solve $f --method nrr-heuristic $SC --seed $seed --time $budget --json 2>/dev/null)
echo "{\"scorer\":\"$scorer\",\"threads\":${THREADS:-1},\"run\":$line}" >> $out/runs.jsonl
