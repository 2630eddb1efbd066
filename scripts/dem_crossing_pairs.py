"""Share of Verlet pairs that cross between the DEM engine's owner-computes ranges, for 2-64 parts,
under the sphere orderings the engine could use (a design aid for threading, #16).

  python3 scripts/dem_crossing_pairs.py CHECKPOINT.h5

Reads a granflow DEM checkpoint (dem, steady or h_stop), renumbers its moving spheres as the
engine does (cells of 2 r_max + skin, z-major, the base in front; version-2 checkpoints hold
the rained order) or by blocks along x, splits them into P ranges of equal cost (a sphere 1, a
pair 1, a touching pair 3, as DemEngine::partitionSpheres) and prints the crossing share.
The periodic box is taken from the base lattice's extent.
"""
import h5py, numpy as np, sys
f = h5py.File(sys.argv[1], 'r')
root = '/engine' if '/engine' in f else '/bed'
P = f[root + '/particles']
x, y, z, r, im = (np.array(P[k]) for k in ('x', 'y', 'z', 'radius', 'inv_mass'))
i = np.array(f[root + '/pairs/i']).astype(int); j = np.array(f[root + '/pairs/j']).astype(int)
touch = np.array(f[root + '/pairs/touching']) > 0
n = len(x); fixed = im == 0
lead = 0
while lead < n and fixed[lead]: lead += 1
# box from the chute: periodic L, W approximated by the extent of the base
Lx = np.ceil(x[:lead].max()); Ly = np.ceil(y[:lead].max())
cell = 2 * r[lead:].max() + 0.1
def order_by(key):
    o = np.arange(n)
    mv = np.arange(lead, n)
    o[lead:] = mv[np.lexsort(key(mv)[::-1])]  # stable by key tuple
    return o
def cells(mv):
    nx, ny = max(1, int(Lx // cell)), max(1, int(Ly // cell))
    cx = np.minimum((x[mv] % Lx) / (Lx / nx), nx - 1).astype(int)
    cy = np.minimum((y[mv] % Ly) / (Ly / ny), ny - 1).astype(int)
    cz = ((z[mv] - z[mv].min()) // cell).astype(int)
    return cx, cy, cz
def zmajor(mv):
    cx, cy, cz = cells(mv); return (cz, cy, cx, mv)
def xblocks(B):
    def k(mv):
        cx, cy, cz = cells(mv); bx = (x[mv] % Lx) * B // Lx; return (bx.astype(int), cz, cy, cx, mv)
    return k
def report(name, o, parts=(2, 4, 8, 16, 32, 64)):
    to = np.empty(n, int); to[o] = np.arange(n)
    a, b = to[i], to[j]; a, b = np.minimum(a, b), np.maximum(a, b)
    cost = np.ones(n); np.add.at(cost, a, np.where(touch, 3.0, 1.0))
    cum = np.concatenate([[0], np.cumsum(cost)])
    out = []
    for p in parts:
        cuts = np.searchsorted(cum, cum[-1] * np.arange(1, p) / p)
        part = np.searchsorted(cuts, np.arange(n), side='right')
        out.append('%d: %.1f%%' % (p, 100 * np.mean(part[a] != part[b])))
    print('%-28s' % name, '  '.join(out))
print(f'{sys.argv[1]}: {n} spheres ({lead} base), {len(i)} pairs, box {Lx:.1f} x {Ly:.1f} d, cell {cell:.2f} d')
report('as saved', np.arange(n))
report('z-major cells (the engine)', order_by(zmajor))
for B in (2, 4, 8):
    report(f'{B} x-blocks, then z-major', order_by(xblocks(B)))
