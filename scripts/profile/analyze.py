#!/usr/bin/env python3
"""Stage-grouped self/inclusive profile from `perf record -g` data, with the
inline chains of rd_mesh_prof resolved by addr2line (so inlined functions
and their source lines get their own self/inclusive share).

usage: analyze.py PERF_DATA BINARY OUT_PREFIX [TOP]
writes OUT_PREFIX.txt (report) and prints it.
"""
import collections
import re
import subprocess
import sys

data, binary, out = sys.argv[1], sys.argv[2], sys.argv[3]
TOP = int(sys.argv[4]) if len(sys.argv) > 4 else 15
BIN = binary.split('/')[-1]


def short(name):
    """Strip template arguments, parameter lists and return types."""
    name = name.strip().replace(") const::", ")::")
    if name.startswith('operator') or ' operator' in name:
        pass
    out, depth_a, depth_p = [], 0, 0
    i = 0
    while i < len(name):
        ch = name[i]
        if name.startswith('operator()', i) and depth_a == 0 and depth_p == 0:
            out.append('operator()')
            i += len('operator()')
            continue
        if name.startswith('operator<', i) or name.startswith('operator>', i):
            out.append(name[i:i + 9])
            i += 9
            continue
        if ch == '<':
            depth_a += 1
        elif ch == '>':
            depth_a = max(0, depth_a - 1)
        elif ch == '(' and depth_a == 0:
            # lambda "{lambda(...)#1}" keeps its braces; parameters dropped
            depth_p += 1
        elif ch == ')' and depth_a == 0:
            depth_p = max(0, depth_p - 1)
        elif depth_a == 0 and depth_p == 0:
            out.append(ch)
        i += 1
    s = ''.join(out).strip()
    for q in (' const', ' volatile', ' &&', ' &', ' noexcept'):
        while s.endswith(q):
            s = s[:-len(q)].rstrip()
    # drop leading return type ("void ns::f" -> "ns::f")
    if ' ' in s and 'operator ' not in s and not s.startswith('{'):
        s = s.rsplit(' ', 1)[-1] or s
    s = s.replace('RevisedDelaunay::internal::', 'rd::').replace('RevisedDelaunay::', 'rd::')
    s = s.replace('CGAL::internal::Static_filters_predicates::', 'CGAL::SF::')
    s = s.replace('rd_cli::', '')
    return s or name


def shortfile(path):
    path = re.sub(r'^.*/include/RevisedDelaunay/', '', path)
    path = re.sub(r'^.*/(examples|include)/', r'\1/', path)
    path = path.replace('/usr/include/', '')
    path = re.sub(r' \(discriminator \d+\)', '', path)
    return path


# --- read the samples -------------------------------------------------------
proc = subprocess.run(['perf', 'script', '-i', data, '-F', 'ip,sym,dso', '--no-inline'],
                      capture_output=True, text=True)
samples = []
cur = []
line_re = re.compile(r'^\s*([0-9a-f]+)\s+(.*?)\s+\((.*)\)\s*$')
for line in proc.stdout.splitlines():
    if not line.strip():
        if cur:
            samples.append(cur)
        cur = []
        continue
    m = line_re.match(line)
    if not m:
        continue
    ip, sym, dso = m.group(1), m.group(2), m.group(3)
    sym = re.sub(r'\+0x[0-9a-f]+$', '', sym)
    cur.append((int(ip, 16), sym, dso))
if cur:
    samples.append(cur)

# --- resolve the binary's addresses with inline chains -----------------------
addrs = set()
for s in samples:
    for k, (ip, sym, dso) in enumerate(s):
        if dso.endswith(BIN):
            addrs.add(ip if k == 0 else ip - 1)
addrs = sorted(addrs)
resolved = {}
if addrs:
    inp = '\n'.join('0x%x' % a for a in addrs) + '\n'
    r = subprocess.run(['addr2line', '-a', '-i', '-f', '-C', '-e', binary], input=inp,
                       capture_output=True, text=True)
    lines = r.stdout.splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith('0x'):
            a = int(lines[k], 16)
            k += 1
            chain = []
            while k < len(lines) and not lines[k].startswith('0x'):
                fn = lines[k]
                loc = lines[k + 1] if k + 1 < len(lines) else '??:0'
                chain.append((short(fn), shortfile(loc)))
                k += 2
            resolved[a] = chain  # innermost first
        else:
            k += 1


def kind_of(fn, loc):
    if loc.startswith(('c++/', 'x86_64-linux-gnu')) or fn.startswith(('std::', '__gnu_cxx::')):
        return 'stl'
    if fn.startswith('rd::qm::'):
        return 'qm'
    if loc.startswith(('CGAL/', 'boost/', 'eigen3/')) or fn.startswith(('CGAL::', 'boost::', 'Eigen::')):
        return 'cgal'
    if loc == '?':
        return 'other'
    return 'proj'


def expand(s):
    """Frames innermost first as (function, file:line, kind)."""
    frames = []
    for k, (ip, sym, dso) in enumerate(s):
        if dso.endswith(BIN):
            a = ip if k == 0 else ip - 1
            for fn, loc in resolved.get(a, [(short(sym), '?')]):
                frames.append((fn, loc, kind_of(fn, loc)))
        else:
            lib = dso.split('/')[-1]
            frames.append((short(sym) + ' [' + lib.split('.so')[0] + ']', lib, 'ext'))
    return frames


def attribute(fr):
    """(self label, project line): STL and qm helpers merged into their
    project caller, CGAL reported at its entry, external libraries as is."""
    j = next((i for i, f in enumerate(fr) if f[2] == 'proj'), None)
    if j is None:
        return fr[0][0], fr[0][1]
    if fr[0][2] == 'ext':
        label = fr[0][0]
    else:
        cg = [i for i in range(j) if fr[i][2] == 'cgal']
        label = fr[max(cg)][0] if cg else fr[j][0]
    return label, fr[j][1] + '  ' + fr[j][0]


WRAPPERS = {'main', '__libc_start_call_main [libc]', 'run_algorithm', 'with_core_policies', 'operator()',
            'rd::run_stage', 'rd::Revised_mesher_3::stage', 'rd::Revised_mesher_3::run',
            'rd::revised_delaunay_mesh_3', '__libc_start_main_impl [libc]', '_start'}


# --- stages -----------------------------------------------------------------
STAGES = [
    ('optimize surface', re.compile(r'Revised_mesher_3::optimize\b')),
    ('preset points', re.compile(r'Revised_mesher_3::preset\b')),
    ('Delaunay insertion', re.compile(r'Revised_mesher_3::(insert|build|state_facets)\b')),
    ('boundary recovery', re.compile(r'Revised_mesher_3::(recover_stage|recover)\b')),
    ('cut', re.compile(r'Revised_mesher_3::(cut|extract|tag_boundary)\b')),
    ('eliminate slivers', re.compile(r'Revised_mesher_3::slivers\b|eliminate_slivers_3|Sliver_eliminator_3')),
    ('check promise', re.compile(r'Revised_mesher_3::check_promise')),
    ('read surface', re.compile(r'rd::read_surface\b')),
    ('quality report', re.compile(r'compute_quality_3')),
]


def stage_of(frames):
    # outermost first: the first stage function met from main downwards
    for fn, loc, kind in reversed(frames):
        for name, rx in STAGES:
            if rx.search(fn):
                return name
    return 'other'


total = len(samples)
by_stage = collections.defaultdict(list)
for s in samples:
    fr = expand(s)
    by_stage[stage_of(fr)].append(fr)

out_lines = []
P = out_lines.append
P('samples: %d (%s)' % (total, data))
P('')
P('%-20s %8s %7s' % ('stage', 'samples', '% total'))
order = [n for n, _ in STAGES] + ['other']
for name in order:
    n = len(by_stage.get(name, []))
    if n:
        P('%-20s %8d %6.1f%%' % (name, n, 100.0 * n / total))
P('')


def table(frs, title, top):
    n = len(frs)
    self_fn = collections.Counter()
    self_line = collections.Counter()
    incl_fn = collections.Counter()
    incl_line = collections.Counter()
    for fr in frs:
        if not fr:
            continue
        label, pline = attribute(fr)
        self_fn[label] += 1
        self_line[pline] += 1
        seen = set()
        seenl = set()
        for fn, loc, kind in fr:
            if kind in ('stl', 'qm') or fn in WRAPPERS:
                continue
            if fn not in seen:
                seen.add(fn)
                incl_fn[fn] += 1
            if kind == 'proj' and loc not in seenl and not loc.startswith('examples/'):
                seenl.add(loc)
                incl_line[loc + '  ' + fn] += 1
    P('=== %s: %d samples (%.1f%% of total) ===' % (title, n, 100.0 * n / total))
    def table(heading, counter, rows):
        P(heading)
        for what, c in counter.most_common(rows):
            P('  %6.2f%% %6.2f%%  %s' % (100.0 * c / total, 100.0 * c / n, what))
    table('-- top %d by self (%% of total | %% of stage); STL and vector helpers merged into the caller, CGAL at its entry' % top,
          self_fn, top)
    table('-- top %d by inclusive (%% of total | %% of stage)' % top, incl_fn, top + 12)
    table('-- top %d project source lines by self (STL/CGAL/libm time charged to the calling project line)' % top,
          self_line, top)
    table('-- top %d project source lines by inclusive' % top, incl_line, top + 10)
    P('')


allfr = [fr for name in order for fr in by_stage.get(name, [])]
table(allfr, 'whole run', TOP)
for name in order:
    frs = by_stage.get(name, [])
    if len(frs) >= max(5, total // 200):
        table(frs, 'stage: ' + name, TOP)

open(out + '.txt', 'w').write('\n'.join(out_lines) + '\n')
print('\n'.join(out_lines))

import pickle
pickle.dump({k: v for k, v in by_stage.items()}, open(out + '.pkl', 'wb'))
