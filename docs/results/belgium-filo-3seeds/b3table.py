import json,sys,csv,statistics as st
runs=[json.loads(l) for l in open(sys.argv[1]+'/runs.jsonl')]
sav={}
for l in open(sys.argv[1]+'/savings.jsonl'):
    j=json.loads(l); sav[j['instance']]=j['cost']
filo={r['instance']:r for r in csv.DictReader(open('../shared/anchors/filo2-belgium-short.csv'))}
order=[r for r in filo]
print('| instance | n | budget (s) | savings gap % | seed 1 | seed 2 | seed 3 | mean | min–max | at 10 % of the budget (mean) | iterations (mean) | routes | peak RSS (MiB) | FILO2 mean (min–max) |')
print('| --- | --: | --: | --: | --: | --: | --: | --: | --: | --: | --: | --: | --: | --: |')
means=[];fm=[];below=0
for inst in order:
    rs=sorted([r for r in runs if r['instance']==inst], key=lambda r:r['seed'])
    if not rs: continue
    g=[r['gap_percent'] for r in rs]
    bks=rs[0]['bks']; b=rs[0]['budget_s']
    at10=[]
    for r in rs:
        tr=[p for p in r['trajectory'] if p['seconds']<=0.1*b]
        if tr: at10.append(100*(tr[-1]['best_cost']-bks)/bks)
    m=st.mean(g); means.append(m); f=filo[inst]; fm.append(float(f['mean_gap_pct']))
    if m < float(f['mean_gap_pct']): below+=1
    cells=['%.2f'%x for x in g]+['']*(3-len(g))
    print(f"| {inst} | {rs[0]['n']} | {b:.0f} | {100*(sav[inst]-bks)/bks:.2f} | "+' | '.join(cells)+f" | **{m:.2f}** | {min(g):.2f}–{max(g):.2f} | {st.mean(at10):.2f} | {st.mean(r['iterations'] for r in rs):.0f} | {'/'.join(str(r['routes']) for r in rs)} | {max(r['peak_rss_kib'] for r in rs)//1024} | {float(f['mean_gap_pct']):.3f} ({float(f['min_gap_pct']):.2f}–{float(f['max_gap_pct']):.2f}) |")
print(f"| mean | | | | | | | **{st.mean(means):.3f}** | | | | | | {st.mean(fm):.3f} |")
print('below FILO2 mean on', below, 'of', len(means))
for s in (1,2,3):
    g=[r['gap_percent'] for r in runs if r['seed']==s]
    if len(g)==10: print('seed',s,'mean %.3f'%st.mean(g))
