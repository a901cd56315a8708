#!/bin/bash
# one.sh NRR INSTANCE SCORER SEED BUDGET OUTDIR : one `nrr solve --method nrr-heuristic` run,
# its JSON line appended to OUTDIR/runs.jsonl. INSTANCE: a Belgium or Italy name, or
# genNk, e.g. gen200k (`nrr generate --dist mixed --n 200000 --count 1 --seed 7`, made in
# $GEN, default /tmp/nrr-gen, if missing). SCORER: preset (the preset's own: by-count, the
# delegate from 300 candidate SGs) | random | potential | recency | delegate
# (the shipped models/delegate-sisr) | delegate-NAME (docs/results/delegate/models/
# delegate-NAME, a model tried on the way), either with `+xW` for exploration W and/or `+oM`
# for the online correction with a memory of M calls (`search.scorer.online_memory`); any
# scorer with `+sK` to recreate K SGs a call (`search.selector.max`, preset 16) and/or `+tT`
# for SGs of at least T tours (`search.subgraphs.min_tours`, preset 16); `preset+mM` for the
# preset's delegate up to M candidate SGs (`search.scorer.max_candidates`, preset 10,000);
# `preset+rR` for the preset's delegate until it has recreated R times the candidates
# (`search.scorer.max_recreations`, preset 40; `preset+r1e9`: never stops, the preset before
# session 37). Threads: $THREADS (default 1). With $TRAJECTORY set, the run's anytime
# trajectory goes to $TRAJECTORY/INSTANCE_SCORER_SEED_BUDGET.csv (`seconds,best_cost`).
# Run from the repository root.
nrr=$1; inst=$2; scorer=$3; seed=$4; budget=$5; out=$6
D=../shared/data; GEN=${GEN:-/tmp/nrr-gen}
case $inst in
  gen*k) n=${inst#gen}; n=$((${n%k} * 1000)); f=$GEN/mixed_n${n}_s7_000.vrp
    [ -f "$f" ] || "$nrr" generate --dist mixed --n $n --count 1 --seed 7 --out "$GEN" >&2 ;;
  Valle-D-Aosta|Molise) f=$D/italy/$inst.vrp ;;
  *) f=$D/cvrplib/Belgium/$inst.vrp ;;
esac
name=${scorer%%+*}
case $name in
  preset) SC=() ;;
  delegate) SC=(--scorer delegate) ;;
  delegate-*) SC=(--scorer delegate --nsf-model "docs/results/delegate/models/$name") ;;
  *) SC=(--scorer "$name") ;;
esac
IFS=+ read -ra opts <<< "${scorer#"$name"}"
for o in "${opts[@]}"; do
  case $o in
    x*) SC+=(--nsf-exploration "${o#x}") ;;
    o*) SC+=(--set "search.scorer.online_memory=${o#o}") ;;
    s*) SC+=(--set "search.selector.max=${o#s}") ;;
    t*) SC+=(--set "search.subgraphs.min_tours=${o#t}") ;;
    m*) SC+=(--set "search.scorer.max_candidates=${o#m}") ;;
    r*) SC+=(--set "search.scorer.max_recreations=${o#r}") ;;
  esac
done
if [ -n "$TRAJECTORY" ]; then
  mkdir -p "$TRAJECTORY"; SC+=(--trajectory "$TRAJECTORY/${inst}_${scorer}_${seed}_${budget}.csv")
fi
line=$(RAYON_NUM_THREADS=${THREADS:-1} "$nrr" solve "$f" --method nrr-heuristic "${SC[@]}" \
  --seed "$seed" --time "$budget" --json 2>/dev/null)
echo "{\"scorer\":\"$scorer\",\"threads\":${THREADS:-1},\"budget\":$budget,\"run\":$line}" >> "$out/runs.jsonl"
