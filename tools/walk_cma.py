#!/usr/bin/env python3
"""CMA-ES over `nao3d trial walk --json`: tunes fields of params/walk.toml's
[default] block (issue 6).

Each sample is a copy of the start file with the chosen fields replaced (the
[type.N] blocks are kept), scored by `nao3d trial walk --definition FILE
--type T --seconds S --trials N --json` for every --type given: the fitness
of a sample is the smallest of the types' mean fitnesses (metres along the
direction in S seconds, less the fall penalty), so a sample that falls on
any type scores low. CMA-ES minimises minus that. The search runs in
normalised coordinates: field f moves by its scale per unit of CMA's step.

  tools/walk_cma.py --start params/walk.toml --out /tmp/walk-cma \\
      --field step_duration:0.02 --field max_forward:0.1 --type 0 \\
      --seconds 12 --generations 30

Writes, in --out: gen<G>-<k>.toml for every sample, log.jsonl (one line a
sample) and best.toml (the best so far). Only calls nao3d commands.
"""
import argparse
import json
import os
import re
import subprocess
from concurrent.futures import ThreadPoolExecutor


def read_default(text, fields):
    """The start values of `fields` in the file's [default] block."""
    block = text.split('\n[default]', 1)[1].split('\n[', 1)[0]
    values = []
    for name in fields:
        m = re.search(rf'^{re.escape(name)}\s*=\s*(\S+)', block, re.M)
        if not m:
            raise SystemExit(f'[default] has no field {name}')
        values.append(float(m.group(1)))
    return values


def write_sample(text, fields, values, path):
    """The start file with the [default] fields set to `values`."""
    head, rest = text.split('\n[default]', 1)
    block, sep, tail = rest.partition('\n[')
    for name, v in zip(fields, values):
        block = re.sub(rf'^({re.escape(name)}\s*=\s*)\S+', lambda m: m.group(1) + repr(float(v)), block,
                       count=1, flags=re.M)
    with open(path, 'w') as f:
        f.write(head + '\n[default]' + block + sep + tail)


def evaluate(args, path, robot_type):
    """Mean fitness and falls of one sample on one type."""
    cmd = [args.nao3d, 'trial', 'walk', '--definition', path, '--type', str(robot_type), '--seconds',
           str(args.seconds), '--trials', str(args.trials), '--data', args.data, '--json'] + args.trial_arg
    out = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    if out.returncode != 0:
        return -100.0, args.trials
    doc = json.loads(out.stdout)
    rows = [r['values'] for r in doc['rows']]
    if not rows:
        return -100.0, args.trials
    # values: fitness, fell, speed, along, lateral, turn, time, wall
    fit = sum(r[0] for r in rows) / len(rows)
    lateral = sum(abs(r[4]) for r in rows) / len(rows)
    return fit - args.lateral_weight * lateral, sum(r[1] > 0.5 for r in rows)


def score(args, path):
    results = [evaluate(args, path, t) for t in args.type]
    return min(f for f, _ in results), sum(n for _, n in results), results


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--start', required=True, help='walk parameter file to start from')
    ap.add_argument('--field', action='append', required=True, help='NAME:SCALE (repeat)')
    ap.add_argument('--type', action='append', type=int, help='robot type to score on (repeat; default 0)')
    ap.add_argument('--seconds', type=float, default=10.0)
    ap.add_argument('--trials', type=int, default=1)
    ap.add_argument('--parallel', type=int, default=1, help='samples scored at once (one server each)')
    ap.add_argument('--lateral-weight', type=float, default=0.0, help='metres of fitness per metre of drift')
    ap.add_argument('--sigma', type=float, default=1.0)
    ap.add_argument('--popsize', type=int, default=None)
    ap.add_argument('--generations', type=int, default=20)
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--out', required=True)
    ap.add_argument('--data', default=os.path.join(os.path.dirname(os.path.abspath(__file__)), '..'))
    ap.add_argument('--nao3d', default=os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'target',
                                                    'release', 'nao3d'))
    ap.add_argument('--trial-arg', action='append', default=[], help='extra argument for nao3d trial walk')
    args = ap.parse_args()
    args.type = args.type or [0]
    import cma
    fields = [f.split(':')[0] for f in args.field]
    scales = [float(f.split(':')[1]) for f in args.field]
    text = open(args.start).read()
    x0 = read_default(text, fields)
    os.makedirs(args.out, exist_ok=True)
    opts = {'seed': args.seed, 'maxiter': args.generations, 'verbose': -9}
    if args.popsize:
        opts['popsize'] = args.popsize
    es = cma.CMAEvolutionStrategy([0.0] * len(fields), args.sigma, opts)
    log = open(os.path.join(args.out, 'log.jsonl'), 'a')
    best = None
    gen = 0
    pool = ThreadPoolExecutor(max_workers=args.parallel)
    while not es.stop():
        zs = es.ask()
        paths, values = [], []
        for k, z in enumerate(zs):
            v = [a + s * d for a, s, d in zip(x0, scales, z)]
            path = os.path.join(args.out, f'gen{gen:04d}-{k:02d}.toml')
            write_sample(text, fields, v, path)
            paths.append(path)
            values.append(v)
        scores = list(pool.map(lambda p: score(args, p), paths))
        for k, ((fit, falls, per_type), v, path) in enumerate(zip(scores, values, paths)):
            log.write(json.dumps({'generation': gen, 'sample': k, 'fitness': fit, 'falls': falls,
                                  'per_type': per_type, 'values': dict(zip(fields, v)), 'file': path}) + '\n')
            if best is None or fit > best[0]:
                best = (fit, path)
                write_sample(text, fields, v, os.path.join(args.out, 'best.toml'))
        log.flush()
        print(f'gen {gen}: best of generation {max(s[0] for s in scores):.3f}, '
              f'falls {sum(s[1] for s in scores)}, best {best[0]:.3f} ({best[1]})', flush=True)
        es.tell(zs, [-s[0] for s in scores])
        gen += 1
    print(f'stopped: {es.stop()}; best {best[0]:.3f}: {args.out}/best.toml')


if __name__ == '__main__':
    main()
