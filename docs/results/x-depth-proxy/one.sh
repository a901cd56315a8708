#!/bin/bash
# one.sh TAG INSTANCE SECONDS [--set ...]: one nrr-heuristic run, JSON line appended to runs.jsonl
tag=$1; inst=$2; t=$3; shift 3
X=/work/shared/data/cvrplib/X
out=$(/work/main/target/release/nrr solve $X/$inst.vrp --method nrr-heuristic --seed ${SEED:-1} --time $t --json "$@" 2>/dev/null)
python3 - "$tag" "$inst" "$out" <<'PY' >> /work/exp/s17/runs-$tag.jsonl
import json,sys
tag,inst,out=sys.argv[1:4]
r=json.loads(out)
r2={k:v for k,v in r.items() if k not in('solution','routes','trajectory','config')}
r2['tag']=tag; r2['inst']=inst
sys.stdout.write(json.dumps(r2)+"\n")
PY
tail -1 /work/exp/s17/runs-$tag.jsonl | cut -c1-300
