"""Summary of runs.jsonl: per instance, threads, budget and scorer, the mean gap % (cost on
instances without a BKS) ± half range over seeds, iterations and the scoring share of the run;
then, per instance, each scorer's mean against random's and whether it is below random by
more than the larger of the two half ranges ("win"), above by more ("loss") or neither.
Usage: python3 docs/results/delegate/summary.py [--base SCORER] FILE...; `--base` compares
against SCORER (e.g. `random+s8`) instead of random."""
import collections
import json
import statistics as st
import sys

args = sys.argv[1:]
base_scorer = "random"
if args[:1] == ["--base"]:
    base_scorer, args = args[1], args[2:]
rows = [json.loads(line) for f in args for line in open(f) if line.strip()]
runs = collections.defaultdict(dict)  # (instance, threads, budget, scorer) -> seed -> run
for r in rows:
    run = r["run"]
    runs[(run["instance"], r["threads"], r["budget"], r["scorer"])][run["seed"]] = run


def value(run):
    gap = run.get("gap_percent")
    return gap if gap is not None else run["cost"]


def stats(by_seed):
    v = [value(x) for x in by_seed.values()]
    return st.mean(v), (max(v) - min(v)) / 2, v


for key, by_seed in sorted(runs.items()):
    inst, threads, budget, scorer = key
    m, h, v = stats(by_seed)
    x = list(by_seed.values())
    share = st.mean(y["score_seconds"] / y["seconds"] * 100 for y in x)
    fmt = (lambda a: f"{a:.3f}") if m < 1000 else (lambda a: f"{a:,.0f}")
    print(f"{inst:14s} {threads}t {budget:>4}s {scorer:9s} n={len(v)} {fmt(m)} ± {fmt(h)} "
          f"[{', '.join(fmt(a) for a in v)}] it {st.mean(y['iterations'] for y in x):.0f} "
          f"score {share:.2f} %")
print()
verdicts = collections.Counter()
for (inst, threads, budget, scorer), by_seed in sorted(runs.items()):
    base = runs.get((inst, threads, budget, base_scorer))
    if scorer == base_scorer or not base or set(base) != set(by_seed):
        continue
    m, h, _ = stats(by_seed)
    mb, hb, _ = stats(base)
    spread = max(h, hb)
    verdict = "win" if m < mb - spread else "loss" if m > mb + spread else "tie"
    verdicts[(scorer, threads, budget, verdict)] += 1
    rel = (m - mb) / mb * 100 if mb > 1000 else m - mb
    unit = "% of cost" if mb > 1000 else "points"
    print(f"{inst:14s} {threads}t {budget:>4}s {scorer:9s} vs {base_scorer}: {rel:+.3f} {unit} "
          f"(spread {spread / mb * 100 if mb > 1000 else spread:.3f}) {verdict}")
print()
for k, n in sorted(verdicts.items()):
    print(*k, n)
