#!/usr/bin/env python3
"""Breakdown of the sliver stage by operation (call-site lines of
eliminate_slivers_3.h), from the .pkl written by analyze.py."""
import pickle, sys
by_stage = pickle.load(open(sys.argv[1] + '.pkl', 'rb'))
total = sum(len(v) for v in by_stage.values())
E = 'eliminate_slivers_3.h:'
rules = [
    ('try_insert > place_in_kernel: compass search (cone evaluations)', [E + '594']),
    ('try_insert > place_in_kernel: cavities of the candidates', [E + '563']),
    ('try_insert > place_in_kernel: rest', [E + '507']),
    ('try_insert > insertion_cavity of the candidates (BW + star-shaped growth)', [E + '498']),
    ('try_insert > replace + touch_after_flip', [E + '512', E + '514', E + '516']),
    ('try_insert > rest (candidates, circumcenter)', [E + '770']),
    ('try_flip > best_flip (2-3/3-2/4-4 search)', [E + '287']),
    ('try_flip > touch_after_flip (2-hop + vertex stars, pushes)', [E + '307']),
    ('try_flip > replace', [E + '299']),
    ('try_flip > rest', [E + '752']),
    ('try_moves > improve_vertex', [E + '333']),
    ('try_moves > touch_after_move', [E + '337']),
    ('try_moves > rest', [E + '760']),
    ('try_collapse', [E + '765']),
    ('queue: q.pop()', [E + '748']),
    ('queue: q.top()', [E + '747']),
    ('pop checks (stale / dirty / marked)', [E + '750']),
    ('pass setup: push every dirty marked cell', [E + '729', E + '730']),
    ('back_to_edge_sd (scan all cells)', [E + '137', E + '142']),
    ('summarize (tet_measures of all cells)', [E + '121', E + '150']),
    ('workspace ctor (rescore all)', [E + '123']),
    ('ws.finish (compact + boundary map)', [E + '149']),
    ('m_dirty.assign', [E + '146']),
]
frs = by_stage.get('eliminate slivers', [])
from collections import Counter
cnt = Counter()
for fr in frs:
    locs = set(f[1] for f in fr)
    lab = None
    for name, keys in rules:
        if any(k in locs for k in keys):
            lab = name
            break
    if lab is None:
        # outside the eliminator: the mesher's before/after summaries
        proj = [f for f in fr if f[2] == 'proj']
        lab = 'other: ' + (proj[-1][1] if False else next((f[1] + ' ' + f[0] for f in fr if f[2] == 'proj' and 'revised_delaunay_mesh_3.h' in f[1] and not f[1].endswith(':219') ), '?'))
    cnt[lab] += 1
n = len(frs)
print('sliver stage: %d samples = %.1f%% of the run' % (n, 100.0 * n / total))
print('%7s %7s  %s' % ('% run', '% stage', 'operation'))
for lab, c in cnt.most_common():
    if 100.0 * c / n >= 0.2:
        print('%6.2f%% %6.2f%%  %s' % (100.0 * c / total, 100.0 * c / n, lab))
