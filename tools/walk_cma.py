#!/usr/bin/env python3
"""CMA-ES over `nao3d bench walk --json`: tunes fields of params/walk.toml's
[default] block (issue 6).

Each sample is a copy of the start file with the chosen fields replaced (the
[type.N] blocks are kept), put as params/walk.toml into a data folder beside
it (the other data files linked from --data) and scored by `nao3d bench walk
--direction D --type T --seconds S --distance 1000 --trials N --data DIR
--json` for every --case D:T:TARGET given: a case's fitness is the distance
along D (degrees turned for turn) in S seconds, less --lateral-weight times
the drift, over TARGET, less 1 for a fall; a sample scores the smallest of
its cases, so one that falls anywhere scores low. CMA-ES minimises minus
that. The search runs in normalised coordinates: field f moves by its scale
per unit of CMA's step.

  tools/walk_cma.py --start params/walk.toml --out /tmp/walk-cma \\
      --field step_duration:0.02 --field max_forward:0.1 \\
      --case forward:0:10 --case sideways:0:5 --seconds 12 --generations 30

With --joint-speed-weight W a sample also loses W times how far its planned
leg joints go past the motors' top speeds (examples/walk_joint_speed's
`worst ratio` at --joint-speed-probe TYPE:FORWARD, less 1, when above 1), so
that the search prefers plans the robot can follow (build the example first:
cargo build --release --example walk_joint_speed).

Writes, in --out: gen<G>-<k>.toml for every sample, log.jsonl (one line a
sample) and best.toml (the best so far). Only calls nao3d commands.
"""
import argparse
import json
import os
import re
import subprocess
from concurrent.futures import ThreadPoolExecutor


def read_default(text, fields, table='default'):
    """The start values of `fields` in the file's [table] block."""
    if f'\n[{table}]' not in text:
        raise SystemExit(f'no [{table}] block')
    block = text.split(f'\n[{table}]', 1)[1].split('\n[', 1)[0]
    values = []
    for name in fields:
        m = re.search(rf'^{re.escape(name)}\s*=\s*(\S+)', block, re.M)
        if not m:
            raise SystemExit(f'[{table}] has no field {name}')
        values.append(float(m.group(1)))
    return values


def write_sample(text, fields, values, path, table='default'):
    """The start file with the [table] fields set to `values`."""
    head, rest = text.split(f'\n[{table}]', 1)
    block, sep, tail = rest.partition('\n[')
    for name, v in zip(fields, values):
        block = re.sub(rf'^({re.escape(name)}\s*=\s*)\S+', lambda m: m.group(1) + repr(float(v)), block,
                       count=1, flags=re.M)
    with open(path, 'w') as f:
        f.write(head + f'\n[{table}]' + block + sep + tail)


def data_dir(args, path):
    """A data folder for `nao3d bench walk --data`: the project's data
    files, with the sample as params/walk.toml."""
    d = path + '.data'
    os.makedirs(os.path.join(d, 'params'), exist_ok=True)
    for name in os.listdir(args.data):
        if name in ('formations', 'motions', 'setplays') and not os.path.exists(os.path.join(d, name)):
            os.symlink(os.path.abspath(os.path.join(args.data, name)), os.path.join(d, name))
    for name in os.listdir(os.path.join(args.data, 'params')):
        target = os.path.join(d, 'params', name)
        if name != 'walk.toml' and not os.path.exists(target):
            os.symlink(os.path.abspath(os.path.join(args.data, 'params', name)), target)
    with open(path) as src, open(os.path.join(d, 'params', 'walk.toml'), 'w') as dst:
        dst.write(src.read())
    return d


def evaluate(args, path, case):
    """Fitness of one sample on one case DIRECTION:TYPE:TARGET: the
    distance along the direction (degrees turned for turn) in --seconds,
    less --lateral-weight times the drift, over TARGET; a fall costs 1."""
    direction, robot_type, target = case.split(':')[:3]
    speed = case.split(':')[3] if case.count(':') >= 3 else ('1000' if direction == 'turn' else '10')
    cmd = [args.nao3d, 'bench', 'walk', '--direction', direction, '--type', robot_type, '--speed', speed, '--seconds',
           str(args.seconds), '--distance', '1000', '--trials', str(args.trials), '--data',
           data_dir(args, path), '--json'] + args.trial_arg
    out = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    if out.returncode != 0:
        return -10.0, args.trials
    rows = [r['values'] for r in json.loads(out.stdout)['rows']]
    if not rows:
        return -10.0, args.trials
    fits = []
    # values: fell, speed, along_m, lateral_m, turn_deg_s, time_s, wall_s
    for fell, _, along, lateral, turn, time, _ in rows:
        if direction == 'turn':
            along, lateral = turn * time, lateral * 100.0
        fits.append((along - args.lateral_weight * abs(lateral)) / float(target) - (1.0 if fell > 0.5 else 0.0))
    return sum(fits) / len(fits), sum(r[0] > 0.5 for r in rows)


def joint_speed_excess(args, path):
    """How far the plan's leg joints go past their top speeds (worst ratio
    less 1, at least 0), from examples/walk_joint_speed."""
    robot_type, forward = args.joint_speed_probe.split(':')
    out = subprocess.run([args.joint_speed_example, path, robot_type, forward, '0', '0'], stdout=subprocess.PIPE,
                         stderr=subprocess.DEVNULL, text=True)
    m = re.search(r'^worst ratio (\S+)', out.stdout, re.M)
    return max(0.0, float(m.group(1)) - 1.0) if m else 10.0


def score(args, path):
    """The smallest case fitness, or with --cap the mean of the case
    fitnesses capped there (a case past its target no longer pays); less
    the joint-speed penalty."""
    results = [evaluate(args, path, c) for c in args.case]
    if args.cap is None:
        fit = min(f for f, _ in results)
    else:
        fit = sum(min(f, args.cap) for f, _ in results) / len(results)
    if args.joint_speed_weight > 0.0:
        fit -= args.joint_speed_weight * joint_speed_excess(args, path)
    return fit, sum(n for _, n in results), results


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--start', required=True, help='walk parameter file to start from')
    ap.add_argument('--field', action='append', required=True, help='NAME:SCALE (repeat)')
    ap.add_argument('--case', action='append', help='DIRECTION:TYPE:TARGET[:SPEED] to score on (repeat; default '
                    'forward:0:10); a sample scores the smallest of its cases')
    ap.add_argument('--seconds', type=float, default=10.0)
    ap.add_argument('--cap', type=float, default=None, help='score the mean of the case fitnesses capped here')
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
    ap.add_argument('--joint-speed-weight', type=float, default=0.0,
                    help='fitness lost per unit of planned leg joint speed over the top speed')
    ap.add_argument('--joint-speed-probe', default='0:0.8', help='TYPE:FORWARD the joint speeds are planned at')
    ap.add_argument('--joint-speed-example', default=os.path.join(os.path.dirname(os.path.abspath(__file__)), '..',
                                                                  'target', 'release', 'examples', 'walk_joint_speed'))
    ap.add_argument('--trial-arg', action='append', default=[], help='extra argument for nao3d bench walk')
    ap.add_argument('--table', default='default', help='the block whose fields are tuned, e.g. type.4.fast '
                    '(a type\'s speed-scheduled fast gait)')
    ap.add_argument('--bound', action='append', default=[], help='NAME:LO:HI, a field kept within [LO, HI] '
                    '(repeat)')
    args = ap.parse_args()
    args.case = args.case or ['forward:0:10']
    import cma
    fields = [f.split(':')[0] for f in args.field]
    scales = [float(f.split(':')[1]) for f in args.field]
    text = open(args.start).read()
    x0 = read_default(text, fields, args.table)
    bounds = {b.split(':')[0]: (float(b.split(':')[1]), float(b.split(':')[2])) for b in args.bound}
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
            v = [min(max(x, bounds[n][0]), bounds[n][1]) if n in bounds else x for n, x in zip(fields, v)]
            path = os.path.join(args.out, f'gen{gen:04d}-{k:02d}.toml')
            write_sample(text, fields, v, path, args.table)
            paths.append(path)
            values.append(v)
        scores = list(pool.map(lambda p: score(args, p), paths))
        for k, ((fit, falls, per_type), v, path) in enumerate(zip(scores, values, paths)):
            log.write(json.dumps({'generation': gen, 'sample': k, 'fitness': fit, 'falls': falls,
                                  'per_case': per_type, 'values': dict(zip(fields, v)), 'file': path}) + '\n')
            if best is None or fit > best[0]:
                best = (fit, path)
                write_sample(text, fields, v, os.path.join(args.out, 'best.toml'), args.table)
        log.flush()
        print(f'gen {gen}: best of generation {max(s[0] for s in scores):.3f}, '
              f'falls {sum(s[1] for s in scores)}, best {best[0]:.3f} ({best[1]})', flush=True)
        es.tell(zs, [-s[0] for s in scores])
        gen += 1
    print(f'stopped: {es.stop()}; best {best[0]:.3f}: {args.out}/best.toml')


if __name__ == '__main__':
    main()
