#!/usr/bin/env python3
"""Reads a UAV_TRACE file (README.md: environment variables) of a run of the stereo pipeline.

Per frame (each span named 'frame', on the thread that runs detect()): each thread's own wall
and CPU time per span name (a span's time less the spans nested in it on the same thread), and
how long both threads work, only one of them, or neither. A thread works where its innermost
span is not a wait (a name ending in '.wait', such as 'pool.wait': the pool's caller waiting
for bands others run); the frame's thread also between spans (its serial code), the others only
inside a 'pool.band'.

Usage: trace_timeline.py TRACE [--skip N] [--show median|min]
  --skip N: leave out the first N frames (default 2: first-touch allocations)
  --show: print the median (or fastest) frame's own times per span and its intervals per
          thread (those longer than 20 us)."""
import statistics
import sys
from collections import defaultdict


def load(path):
    spans = []
    for line in open(path):
        t, name, w0, w1, c0, c1 = line.split()
        spans.append((int(t), name, int(w0), int(w1), int(c0), int(c1)))
    return spans


def own_times(spans):
    """(wall, cpu) of each span less those of the spans nested in it on its thread."""
    own = [[s[3] - s[2], s[5] - s[4]] for s in spans]
    by_thread = defaultdict(list)
    for i, s in enumerate(spans):
        by_thread[s[0]].append(i)
    for ids in by_thread.values():
        ids.sort(key=lambda i: (spans[i][2], -spans[i][3]))
        stack = []
        for i in ids:
            while stack and spans[stack[-1]][3] <= spans[i][2]:
                stack.pop()
            if stack:
                own[stack[-1]][0] -= spans[i][3] - spans[i][2]
                own[stack[-1]][1] -= spans[i][5] - spans[i][4]
            stack.append(i)
    return own


def intervals(spans, ids, f0, f1, is_main):
    """[(a, b, working, innermost name)] covering [f0, f1) for one thread's spans `ids`."""
    cuts = sorted({f0, f1} | {min(max(spans[i][k], f0), f1) for i in ids for k in (2, 3)})
    out = []
    for a, b in zip(cuts, cuts[1:]):
        m = (a + b) / 2
        inner = None
        for i in ids:
            if spans[i][2] <= m < spans[i][3] and (inner is None or spans[i][2] >= spans[inner][2]):
                inner = i
        name = spans[inner][1] if inner is not None else ('(serial)' if is_main else '(idle)')
        working = not name.endswith('.wait') and (is_main or inner is not None)
        if out and out[-1][2] == working and out[-1][3] == name:
            out[-1][1] = b
        else:
            out.append([a, b, working, name])
    return out


def main():
    args = sys.argv[1:]
    if not args:
        sys.exit(__doc__)
    skip = int(args[args.index('--skip') + 1]) if '--skip' in args else 2
    show = args[args.index('--show') + 1] if '--show' in args else None
    spans = load(args[0])
    own = own_times(spans)
    frames = sorted((i for i, s in enumerate(spans) if s[1] == 'frame'), key=lambda i: spans[i][2])
    frames = frames[skip:]
    if not frames:
        sys.exit('no frames in the trace')
    main_thread = spans[frames[0]][0]
    threads = sorted({s[0] for s in spans})
    label = {t: 'main' if t == main_thread else f'w{t}' for t in threads}
    rows = []
    for fi in frames:
        f0, f1 = spans[fi][2], spans[fi][3]
        inside = [i for i, s in enumerate(spans) if s[2] >= f0 and s[3] <= f1]
        per = defaultdict(lambda: [0, 0, 0])
        cpu = defaultdict(int)
        for i in inside:
            key = (spans[i][0], spans[i][1])
            per[key][0] += own[i][0]
            per[key][1] += own[i][1]
            per[key][2] += 1
            cpu[spans[i][0]] += own[i][1]
        ivs = {t: intervals(spans, [i for i in inside if spans[i][0] == t], f0, f1,
                            t == main_thread) for t in threads}
        cuts = sorted({p for t in threads for iv in ivs[t] for p in iv[:2]})
        share = defaultdict(int)
        pos = {t: 0 for t in threads}
        for a, b in zip(cuts, cuts[1:]):
            working = []
            for t in threads:
                while ivs[t][pos[t]][1] <= a:
                    pos[t] += 1
                if ivs[t][pos[t]][2]:
                    working.append(t)
            key = ('both' if len(working) > 1 else
                   'main only' if working == [main_thread] else
                   'other only' if working else 'neither')
            share[key] += b - a
        rows.append(dict(frame=fi, wall=f1 - f0, per=per, share=share, cpu=cpu, ivs=ivs, f0=f0))
    ms = 1e6
    walls = [r['wall'] for r in rows]
    print(f"{len(rows)} frames: wall median {statistics.median(walls) / ms:.2f} ms "
          f"(min {min(walls) / ms:.2f}, max {max(walls) / ms:.2f})")
    for t in threads:
        print(f"  {label[t]}: CPU in spans, median {statistics.median(r['cpu'][t] for r in rows) / ms:.2f} ms a frame")
    for key in ('both', 'main only', 'other only', 'neither'):
        print(f"  {key:10s} median {statistics.median(r['share'][key] for r in rows) / ms:.2f} ms a frame")
    keys = sorted({k for r in rows for k in r['per']})
    print(f"\n{'thread':6s} {'span':16s} {'wall ms':>8s} {'CPU ms':>8s} {'count':>6s}"
          "   medians over the frames, own time (nested spans left out)")
    for k in keys:
        med = [statistics.median(r['per'][k][j] if k in r['per'] else 0 for r in rows) for j in range(3)]
        print(f"{label[k[0]]:6s} {k[1]:16s} {med[0] / ms:8.3f} {med[1] / ms:8.3f} {med[2]:6.0f}")
    if show:
        order = sorted(rows, key=lambda r: r['wall'])
        r = order[0] if show == 'min' else order[len(order) // 2]
        print(f"\n{show} frame, {r['wall'] / ms:.2f} ms: own time per span")
        for k in sorted(r['per']):
            w, c, n = r['per'][k]
            print(f"{label[k[0]]:6s} {k[1]:16s} {w / ms:8.3f} {c / ms:8.3f} {n:6d}")
        for key in ('both', 'main only', 'other only', 'neither'):
            print(f"  {key:10s} {r['share'][key] / ms:.2f} ms")
        print(f"\n{show} frame: intervals per thread (ms from its start)")
        for t in threads:
            for a, b, working, name in r['ivs'][t]:
                if b - a > 20000:
                    print(f"  {label[t]:5s} {(a - r['f0']) / ms:7.3f} {(b - r['f0']) / ms:7.3f} "
                          f"{'works' if working else 'waits'} {name}")


main()
