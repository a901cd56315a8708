"""Summary of runs.jsonl: per instance and scorer (mean gap % ± half range over seeds,
iterations, scoring share of the run), then the mean over the issue's five instances per seed.
Usage: python3 docs/results/nsf-scorer-v3/summary.py docs/results/nsf-scorer-v3/runs.jsonl"""
import collections
import json
import statistics as st
import sys

FIVE = ["Leuven2", "Antwerp2", "Ghent2", "Brussels1", "Flanders2"]
rows = [json.loads(line) for f in sys.argv[1:] for line in open(f)]
runs = collections.defaultdict(dict)  # (instance, scorer) -> seed -> run
for r in rows:
    runs[(r["run"]["instance"], r["scorer"])][r["run"]["seed"]] = r["run"]
for (inst, scorer), by_seed in sorted(runs.items()):
    v = list(by_seed.values())
    gaps = [x["gap_percent"] for x in v]
    share = st.mean(x["score_seconds"] / x["seconds"] * 100 for x in v)
    print(f"{inst:12s} {scorer:9s} n={len(v)} gap {st.mean(gaps):.3f} ± {(max(gaps) - min(gaps)) / 2:.3f} "
          f"[{', '.join(f'{g:.2f}' for g in gaps)}] it {st.mean(x['iterations'] for x in v):.0f} "
          f"score {share:.2f} %")
print("mean over", ", ".join(FIVE))
for scorer in sorted({s for _, s in runs}):
    seeds = sorted(set.intersection(*(set(runs.get((i, scorer), {})) for i in FIVE)))
    if not seeds:
        continue
    means = [st.mean(runs[(i, scorer)][k]["gap_percent"] for i in FIVE) for k in seeds]
    print(f"  {scorer:9s} seeds {seeds}: {st.mean(means):.3f} ± {(max(means) - min(means)) / 2:.3f} "
          f"[{', '.join(f'{m:.3f}' for m in means)}]")
