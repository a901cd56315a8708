import json,csv,sys
old={}
for l in open('docs/results/x-filo2-times/runs.jsonl'):
    r=json.loads(l); old[r['instance']]=r
new={}
for l in open('docs/results/x-filo2-times-deepen/runs.jsonl'):
    r=json.loads(l); new[r['instance']]=r
filo={row['instance']:row for row in csv.DictReader(open('../shared/anchors/filo2-x-n501-short.csv'))}
so=sn=sf=0; k=0; better=0; belowf=0
for inst,r in new.items():
    o=old[inst]; go=100*(o['cost']-r['bks'])/r['bks']; gn=r['gap_percent']; gf=float(filo[inst]['mean_gap_pct'])
    t=r['budget_s']; f=max(1,(t*1000/r['n'])/60)
    print(f"{inst:14s} {t:5.0f}s x{f:4.2f} old {go:.3f} ({o['iterations']}) new {gn:.3f} ({r['iterations']}) filo {gf:.3f}")
    so+=go; sn+=gn; sf+=gf; k+=1; better+= gn<go; belowf+= gn<gf
print(f"n={k} old {so/k:.3f} new {sn/k:.3f} filo {sf/k:.3f} better {better} below filo {belowf}")
