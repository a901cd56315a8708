"""Gap % to the BKS per instance and tag (seeds in order), each tag's mean over the runs every
tag has, and its mean paired difference (± standard error) against the mean of the baseline
tags of the same instance and seed (`--base A,A2`, the preset's two batches, by default).
Usage, in this folder: python3 sum.py [--base T1,T2] A.jsonl B.jsonl ..."""
import collections
import json
import statistics as st
import sys

args = sys.argv[1:]
base_tags = ["A", "A2"]
if args[:1] == ["--base"]:
    base_tags, args = args[1].split(","), args[2:]
by = collections.defaultdict(dict)  # tag -> (instance, seed) -> gap %
insts = []
for f in args:
    for line in open(f):
        r = json.loads(line)
        by[r["tag"]][(r["inst"], r["seed"])] = r["run"]["gap_percent"]
        if r["inst"] not in insts:
            insts.append(r["inst"])
tags = sorted(by)
print("inst".ljust(14) + "".join(t.rjust(16) for t in tags))
for i in insts:
    cells = ["/".join("%.3f" % g for (ii, _), g in sorted(by[t].items()) if ii == i) for t in tags]
    print(i.ljust(14) + "".join(c.rjust(16) for c in cells))
common = sorted(set.intersection(*[set(by[t]) for t in tags]))
print("common runs", len(common))
bases = [t for t in base_tags if t in by]
for t in tags:
    line = f"{t} mean {st.mean(by[t][k] for k in common):.3f} n {len(common)}"
    if bases and len(common) > 1:
        diffs = [by[t][k] - st.mean(by[b][k] for b in bases) for k in common]
        se = st.stdev(diffs) / len(diffs) ** 0.5
        line += f"  vs mean({','.join(bases)}) {st.mean(diffs):+.3f} se {se:.3f}"
    print(line)
