import json, sys, collections
rows = [json.loads(l) for f in sys.argv[1:] for l in open(f)]
by = collections.defaultdict(dict)
insts = []
for r in rows:
    by[r['tag']][(r['inst'], r['seed'])] = r['run']['gap_percent']
    if r['inst'] not in insts: insts.append(r['inst'])
tags = sorted(by)
print('inst'.ljust(14) + ''.join(t.rjust(16) for t in tags))
for i in insts:
    line = i.ljust(14)
    for t in tags:
        v = [g for (ii, s), g in sorted(by[t].items()) if ii == i]
        line += ('/'.join('%.3f' % x for x in v)).rjust(16)
    print(line)
common = set.intersection(*[set(by[t]) for t in tags])
print('common runs', len(common))
for t in tags:
    v = [by[t][k] for k in common]
    print(t, 'mean %.3f' % (sum(v) / len(v)), 'n', len(v))
