"""The Belgium table of docs/benchmarks.md from this folder: `python3 table.py DIR` (run from the
repository root). Per instance: the gap of each seed, their mean and range, the gap at 10 % of
the budget (mean over seeds) beside PyVRP's gap at the full budget (pyvrp.jsonl, one thread),
iterations, routes, peak RSS, FILO2's published short-run mean (min-max)."""
import csv, json, statistics as st, sys

d = sys.argv[1]
runs = [json.loads(l) for l in open(d + '/runs.jsonl')]
sav = {j['instance']: j['cost'] for j in map(json.loads, open(d + '/savings.jsonl'))}
pyvrp = {j['instance']: j for j in map(json.loads, open(d + '/pyvrp.jsonl'))}
filo = {r['instance']: r for r in csv.DictReader(open('../shared/anchors/filo2-belgium-short.csv'))}
print('| instance | n | budget (s) | savings gap % | seed 1 | seed 2 | seed 3 | mean | min–max '
      '| at 10 % of the budget (mean) | PyVRP, full budget | iterations (mean) | routes '
      '| peak RSS (MiB) | FILO2 mean (min–max) |')
print('| --- | --: | --: | --: | --: | --: | --: | --: | --: | --: | --: | --: | --: | --: | --: |')
means, fm, below, anytime = [], [], 0, 0
for inst in filo:
    rs = sorted((r for r in runs if r['instance'] == inst), key=lambda r: r['seed'])
    if not rs:
        continue
    g = [r['gap_percent'] for r in rs]
    bks, b = rs[0]['bks'], rs[0]['budget_s']
    at10 = []
    for r in rs:
        tr = [p for p in r['trajectory'] if p['seconds'] <= 0.1 * b]
        at10.append(100 * (tr[-1]['best_cost'] - bks) / bks if tr else float('inf'))
    m = st.mean(g)
    means.append(m)
    f = filo[inst]
    fm.append(float(f['mean_gap_pct']))
    below += m < float(f['mean_gap_pct'])
    p = pyvrp.get(inst)
    pg = f"{p['gap_pct']:.2f}" if p and p.get('feasible') else 'out of memory'
    anytime += (not p) or (p.get('feasible') and st.mean(at10) < p['gap_pct']) or not p.get('feasible')
    cells = ['%.2f' % x for x in g] + [''] * (3 - len(g))
    print(f"| {inst} | {rs[0]['n']} | {b:.0f} | {100 * (sav[inst] - bks) / bks:.2f} | "
          + ' | '.join(cells)
          + f" | **{m:.2f}** | {min(g):.2f}–{max(g):.2f} | {st.mean(at10):.2f} | {pg} "
          f"| {st.mean(r['iterations'] for r in rs):.0f} | {'/'.join(str(r['routes']) for r in rs)} "
          f"| {max(r['peak_rss_kib'] for r in rs) // 1024} "
          f"| {float(f['mean_gap_pct']):.3f} ({float(f['min_gap_pct']):.2f}–{float(f['max_gap_pct']):.2f}) |")
print(f"| mean | | | | | | | **{st.mean(means):.3f}** | | | | | | | {st.mean(fm):.3f} |")
print('below FILO2 mean on', below, 'of', len(means), '; at 10 % below PyVRP (or PyVRP failed) on', anytime)
for s in (1, 2, 3):
    g = [r['gap_percent'] for r in runs if r['seed'] == s]
    if g:
        print('seed', s, 'instances', len(g), 'mean %.3f' % st.mean(g))
