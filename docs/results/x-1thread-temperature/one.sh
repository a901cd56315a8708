#!/bin/bash
# one.sh BIN TAG INSTANCE SEED TIME [--set k=v ...]: one one-thread `nrr solve` of an X (or any
# CVRPLIB) instance, its JSON appended to TAG.jsonl beside this script. Run from the repository
# root. (The session-33 runs used a copy with absolute paths, /work/screen/one.sh.)
BIN=$1; TAG=$2; INST=$3; SEED=$4; T=$5; shift 5
F=$(ls ../shared/data/cvrplib/*/"$INST".vrp | head -1)
out=$(RAYON_NUM_THREADS=1 "$BIN" solve "$F" --seed "$SEED" --time "$T" --json "$@" 2>/dev/null)
echo "{\"tag\":\"$TAG\",\"inst\":\"$INST\",\"seed\":$SEED,\"time\":$T,\"run\":$out}" \
    >> "$(dirname "$0")/$TAG.jsonl"
