#!/usr/bin/env python3
"""What neighbouring rays share in the octree traversal, from a visit log (visit_log.patch).

For each log (one scalar, one-worker frame; every octant test as pixel, level, C or H, empty or
not, node index) prints:
  - packets: the distinct (level, tree, node) tests of the rays of each PxP block of pixels, as a
    fraction of all tests: what a packet of P x P rays that tested each node once would do at
    best; per level for 4x4 (the level's share of the tests / its distinct fraction);
  - approach: the tests before a ray's first visible leaf (level 1, not empty), of rays that never
    test one, between its first and last visible leaf (and how many of those were empty), and
    after its last;
  - re-tests: tests of the same C octant, found not empty, as the ray's last test at that level
    (the resume's climb back into the parent it left).

usage: visit_sharing.py LOG...   (use /usr/bin/python3: it needs numpy)
"""
import sys

import numpy as np

RECORD = np.dtype([('x', '<u2'), ('y', '<u2'), ('level', 'u1'), ('tree', 'u1'), ('pad', '<u2'), ('idx', '<u4')])
SKEWED, EMPTY = 1, 2   # bits of `tree`


def packets(a, key):
    out = []
    for p in (2, 4, 8, 16):
        pk = ((a['y'] // p).astype(np.uint64) << np.uint64(16)) | (a['x'] // p).astype(np.uint64)
        out.append('%dx%d %.3f' % (p, p, len(np.unique(np.stack([pk, key], axis=1), axis=0)) / len(a)))
    pk = ((a['y'] // 4).astype(np.uint64) << np.uint64(16)) | (a['x'] // 4).astype(np.uint64)
    per_level = []
    for level in sorted(set(a['level'].tolist())):
        m = a['level'] == level
        distinct = len(np.unique(np.stack([pk[m], key[m]], axis=1), axis=0))
        per_level.append('L%d %.2f/%.2f' % (level, m.sum() / len(a), distinct / m.sum()))
    return out, per_level


def approach(a, ray):
    n = len(a)
    index = np.arange(n)
    starts = np.r_[0, np.nonzero(np.diff(ray))[0] + 1]
    of = np.searchsorted(starts, index, side='right') - 1
    empty = (a['tree'] & EMPTY) != 0
    leaves = np.nonzero(~empty & (a['level'] == 1))[0]
    first = np.full(len(starts), n)
    last = np.full(len(starts), -1)
    np.minimum.at(first, of[leaves], leaves)
    np.maximum.at(last, of[leaves], leaves)
    none = first[of] == n
    before = ~none & (index < first[of])
    after = ~none & (index > last[of])
    between = ~none & ~before & ~after
    share = lambda m: '%.3f' % (m.sum() / n)
    levels = lambda m: ' '.join('L%d %s' % (l, share(m & (a['level'] == l))) for l in range(1, 32) if (m & (a['level'] == l)).any())
    return ['rays with tests %d, of which without a visible leaf %d' % (len(starts), int((first == n).sum())),
            'before the first visible leaf %s [%s]' % (share(before), levels(before)),
            'rays without one %s [%s]' % (share(none), levels(none)),
            'between first and last %s (empty %s), after the last %s' % (share(between), share(between & empty), share(after))]


def retests(a, ray):
    rays, levels, trees, nodes = ray.tolist(), a['level'].tolist(), a['tree'].tolist(), a['idx'].tolist()
    count, previous, last = 0, None, {}
    for i in range(len(levels)):
        if rays[i] != previous:
            previous, last = rays[i], {}
        if trees[i] & SKEWED:
            continue
        visible = not (trees[i] & EMPTY)
        if last.get(levels[i]) == (nodes[i], True):
            count += 1
        last[levels[i]] = (nodes[i], visible)
    return count


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for path in sys.argv[1:]:
        a = np.fromfile(path, dtype=RECORD)
        if len(a) == 0:
            print('%s: no tests logged' % path)
            continue
        ray = (a['y'].astype(np.int64) << 16) | a['x']
        key = (a['idx'].astype(np.uint64) << np.uint64(8)) | (a['level'].astype(np.uint64) << np.uint64(1)) | \
              (a['tree'] & SKEWED).astype(np.uint64)
        sharing, per_level = packets(a, key)
        r = retests(a, ray)
        print('%s: %d tests' % (path, len(a)))
        print('  packets, distinct / all: ' + ', '.join(sharing) + '; 4x4 per level (share / distinct): ' + ', '.join(per_level))
        for line in approach(a, ray):
            print('  approach: ' + line)
        print('  re-tests of a not-empty octant just left: %d (%.3f)' % (r, r / len(a)))


if __name__ == '__main__':
    main()
