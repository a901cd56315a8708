import json,sys,collections,statistics as st
rows=[json.loads(l) for f in sys.argv[1:] for l in open(f)]
g=collections.defaultdict(list)
for r in rows:
    g[(r['run']['instance'],r['scorer'],r['threads'])].append(r['run'])
insts=sorted({k[0] for k in g}, key=lambda s:s)
for k in sorted(g):
    v=g[k]; gaps=[x['gap_percent'] for x in v]
    sc=[x['score_seconds']/x['seconds']*100 for x in v]
    print(f"{k[0]:14s} {k[1]:9s} t{k[2]} n={len(v)} gap {st.mean(gaps):.3f} ± {(max(gaps)-min(gaps))/2:.3f} [{', '.join(f'{x:.2f}' for x in gaps)}] it {st.mean([x['iterations'] for x in v]):.0f} score% {st.mean(sc):.2f}")
