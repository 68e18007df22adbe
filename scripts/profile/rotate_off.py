#!/usr/bin/env python3
"""A random rotation of an OFF surface, to 17 digits (session 24's extra rotations).

usage: rotate_off.py IN.off SEED OUT.off

The rotation is a uniform random unit quaternion from Python's random.Random(SEED):
not rd_corpus's rotateN, which draws from std::mt19937. Only plain OFF headers
("OFF" then the counts) are read.
"""
import sys, math, random
src, seed, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
rng = random.Random(seed)
# uniform random rotation from a random unit quaternion
u1,u2,u3 = rng.random(), rng.random(), rng.random()
q = (math.sqrt(1-u1)*math.sin(2*math.pi*u2), math.sqrt(1-u1)*math.cos(2*math.pi*u2), math.sqrt(u1)*math.sin(2*math.pi*u3), math.sqrt(u1)*math.cos(2*math.pi*u3))
x,y,z,w = q
R = [[1-2*(y*y+z*z), 2*(x*y-z*w), 2*(x*z+y*w)],[2*(x*y+z*w), 1-2*(x*x+z*z), 2*(y*z-x*w)],[2*(x*z-y*w), 2*(y*z+x*w), 1-2*(x*x+y*y)]]
tok = open(src).read().split()
assert tok[0] == 'OFF'
nv, nf = int(tok[1]), int(tok[2])
i = 4
with open(out, 'w') as f:
    f.write('OFF\n%d %d 0\n' % (nv, nf))
    for k in range(nv):
        p = [float(t) for t in tok[i:i+3]]; i += 3
        # Left to right, as the C++ side adds (Python 3.12's sum() is compensated).
        f.write('%.17g %.17g %.17g\n' % tuple((R[r][0]*p[0] + R[r][1]*p[1]) + R[r][2]*p[2] for r in range(3)))
    for k in range(nf):
        n = int(tok[i]); f.write(' '.join(tok[i:i+n+1]) + '\n'); i += n+1
