"""Every run of an (instance, scorer, budget, threads) pooled over the files given, whatever
its seed (so two batches of seeds 1–3 give six runs a side): mean, standard deviation, and
against random the difference, its standard error and t = difference / standard error.
Usage: python3 docs/results/delegate/pooled.py FILE...  (session 32: fewer/, explore/ and
explore2/ runs.jsonl for the W = 3 delegate's two batches; session 33: runs.jsonl and
explore-filo2/runs.jsonl for FILO2's times)"""
import collections
import json
import statistics as st
import sys

values = collections.defaultdict(list)  # (instance, budget, threads, scorer) -> gap % or cost
for f in sys.argv[1:]:
    for line in open(f):
        if line.strip():
            r = json.loads(line)
            run = r["run"]
            gap = run.get("gap_percent")
            key = (run["instance"], r["budget"], r["threads"], r["scorer"])
            values[key].append(gap if gap is not None else run["cost"])

for (inst, budget, threads, scorer), v in sorted(values.items()):
    m = st.mean(v)
    sd = st.stdev(v) if len(v) > 1 else 0.0
    line = f"{inst:22s} {threads}t {budget:4d}s {scorer:12s} n={len(v)} mean {m:.6g} sd {sd:.3g}"
    base = values.get((inst, budget, threads, "random"))
    if base and scorer != "random" and len(base) > 1:
        se = (sd**2 / len(v) + st.stdev(base) ** 2 / len(base)) ** 0.5
        diff = m - st.mean(base)
        line += f"  vs random {diff:+.4g} se {se:.3g} t {diff / se if se else 0.0:+.2f}"
    print(line)
