#!/bin/bash
# one.sh INSTANCE SCORER SEED BUDGET OUTDIR : one `nrr solve --method nrr-heuristic` run, its JSON
# line appended to OUTDIR/runs.jsonl. SCORER: random | potential | nsf (the model of
# $NSF_MODEL, default the shipped nsf-sisr) | nsf-old (the earlier model at $NSF_OLD).
# Threads: $THREADS (default 1). Run from the repository root.
inst=$1; scorer=$2; seed=$3; budget=$4; out=$5
B=../shared/data/cvrplib/Belgium; X=../shared/data/cvrplib/X
f=$B/$inst.vrp; [ -f "$f" ] || f=$X/$inst.vrp
case $scorer in
  nsf) SC=(--scorer nsf ${NSF_MODEL:+--nsf-model "$NSF_MODEL"}) ;;
  nsf-old) SC=(--scorer nsf --nsf-model "$NSF_OLD") ;;
  *) SC=(--scorer "$scorer") ;;
esac
line=$(RAYON_NUM_THREADS=${THREADS:-1} target/release/nrr solve "$f" --method nrr-heuristic "${SC[@]}" \
  --seed "$seed" --time "$budget" --json 2>/dev/null)
echo "{\"scorer\":\"$scorer\",\"threads\":${THREADS:-1},\"run\":$line}" >> "$out/runs.jsonl"
