import pickle, sys, collections, re
src = open('analyze.py').read()
a = src.index('def kind_of'); b = src.index('\n\n', src.index('WRAPPERS ='))
exec(src[src.index('def attribute(fr):'):b])
for name in sys.argv[1:]:
    d = pickle.load(open(f'runs/{name}.pkl', 'rb'))
    tot = sum(len(v) for v in d.values())
    out = f'Per-stage top 5 by self time for {name} (% of the stage / % of the run); full lists in `runs/{name}.txt`:\n\n| stage (% of run) | top self functions |\n|---|---|\n'
    for st in ['optimize surface', 'preset points', 'Delaunay insertion', 'boundary recovery', 'cut', 'eliminate slivers', 'quality report', 'read surface']:
        frs = d.get(st, [])
        if not frs: continue
        c = collections.Counter(attribute(fr)[0] for fr in frs if fr)
        n = len(frs)
        cells = '; '.join('`%s` %.0f%% / %.2f%%' % (f, 100 * k / n, 100 * k / tot) for f, k in c.most_common(5))
        out += '| %s (%.1f%%) | %s |\n' % (st, 100 * n / tot, cells)
    open(f'runs/{name}.stages.md', 'w').write(out)
