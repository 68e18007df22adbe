#!/usr/bin/env python3
"""Markdown top-15 tables (self / inclusive, % of the run) with the stages
each function's samples fall in, from the .pkl of analyze.py."""
import pickle, sys, re, collections
sys.argv += []
exec(open('analyze.py').read().split('# --- read the samples')[0].split('data, binary, out')[0])  # imports only
from importlib import util
def attribute_src():
    src = open('analyze.py').read()
    a = src.index('def attribute(fr):'); b = src.index('WRAPPERS =')
    c = src.index('\n\n', src.index('WRAPPERS ='))
    return src[a:b] + src[b:c]
exec(attribute_src())
SHORT = {'optimize surface':'opt', 'preset points':'preset', 'Delaunay insertion':'insert', 'boundary recovery':'recovery',
         'cut':'cut', 'eliminate slivers':'slivers', 'check promise':'check', 'read surface':'read', 'quality report':'quality', 'other':'other'}
skip = re.compile(r'Revised_mesher_3::run::\{lambda|^rd::eliminate_slivers_3$|^rd::Sliver_eliminator_3::run$|^rd::Revised_mesher_3::slivers$')
for name in sys.argv[1:]:
    d = pickle.load(open(f'runs/{name}.pkl', 'rb'))
    tot = sum(len(v) for v in d.values())
    selfc = collections.defaultdict(collections.Counter); inclc = collections.defaultdict(collections.Counter)
    for st, frs in d.items():
        for fr in frs:
            if not fr: continue
            lab, _ = attribute(fr)
            selfc[lab][st] += 1
            seen = set()
            for fn, loc, kind in fr:
                if kind in ('stl', 'qm') or fn in WRAPPERS or fn in seen: continue
                seen.add(fn); inclc[fn][st] += 1
    def where(c):
        n = sum(c.values())
        return ', '.join('%s %d%%' % (SHORT[s], round(100 * v / n)) for s, v in c.most_common(2) if v / n >= 0.05)
    def fmt(cs, title, filt=None):
        rows = sorted(cs.items(), key=lambda kv: -sum(kv[1].values()))
        if filt: rows = [r for r in rows if not filt.search(r[0])]
        s = title + '\n\n| % of run | function | stages (share of its samples) |\n|---:|---|---|\n'
        for fn, c in rows[:15]:
            s += '| %.2f%% | `%s` | %s |\n' % (100 * sum(c.values()) / tot, fn, where(c))
        return s
    md = fmt(selfc, '**Top 15 by self time** (STL and `qm::` vector helpers charged to the calling function, CGAL at its entry point)')
    md += '\n' + fmt(inclc, '**Top 15 by inclusive time** (wrappers main / run / stage lambdas / eliminate_slivers_3 / Sliver_eliminator_3::run omitted)', skip)
    open(f'runs/{name}.tables.md', 'w').write(md)
    print(md)
