"""Seeds 1-3 of the 32 X instances with n >= 501 at FILO2's short-run times:
python3 docs/results/x-filo2-times-deepen/seeds.py  (from the repository root)"""
import csv, json, statistics as st

D = "docs/results/x-filo2-times-deepen"
files = {1: f"{D}/runs.jsonl", 2: f"{D}/seed2/runs.jsonl", 3: f"{D}/seed3/runs.jsonl"}
gaps = {}
for seed, path in files.items():
    try:
        for line in open(path):
            r = json.loads(line)
            gaps.setdefault(r["instance"], {})[seed] = r["gap_percent"]
    except FileNotFoundError:
        pass
filo = {r["instance"]: float(r["mean_gap_pct"])
        for r in csv.DictReader(open("../shared/anchors/filo2-x-n501-short.csv"))}
done = [i for i in filo if len(gaps.get(i, {})) == len(files)]
print("| instance | seed 1 | seed 2 | seed 3 | mean | FILO2 |\n| --- | --: | --: | --: | --: | --: |")
for i in done:
    g = gaps[i]
    m = st.mean(g.values())
    mean = f"**{m:.3f}**" if m < filo[i] else f"{m:.3f}"
    print(f"| {i} | " + " | ".join(f"{g[s]:.3f}" for s in files) + f" | {mean} | {filo[i]:.3f} |")
if done:
    per_seed = [st.mean(gaps[i][s] for i in done) for s in files]
    means = [st.mean(gaps[i].values()) for i in done]
    print(f"{len(done)} instances: seed means " + " / ".join(f"{x:.3f}" for x in per_seed)
          + f", 3-seed mean {st.mean(means):.3f} (FILO2 {st.mean(filo[i] for i in done):.3f}),"
          f" below FILO2 on {sum(m < filo[i] for m, i in zip(means, done))}")
