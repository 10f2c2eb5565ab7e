#!/usr/bin/env python3
"""CMA-ES over `nao3d trial kickoff --json`: the thesis's optimizer loop
(seed/thesis.txt §3.2, §4.5) with a well-kept library, pycma
(`pip install cma`), instead of our own.

The declaration names the parameters and how many values each has
(listing 3.1); the optimizer searches the concatenated vector of all of them.
Each sample becomes a SetplayDefinition file (listing 3.2) in --out, and is
scored by `nao3d trial kickoff --definition FILE --trials N --servers K
--json`: the mean of eq. 4.2 over N attempts. CMA-ES minimises, so it is
given minus the mean fitness.

  tools/cma_optimize.py --declaration setplays/kickoff-high.declaration.xml \
      --start setplays/kickoff-high.definition.xml --trials 20 --servers 2 \
      --generations 50 --out runs/high

Writes, in --out: gen<G>-<k>.definition.xml for every sample, log.jsonl (one
line a sample: generation, index, mean, sd, n, file), best.definition.xml
(the best mean so far) and cma state in the log. Stop it any time: every
sample is on disk.

One nao3d call scores one sample on this machine's K servers. To spread
samples over many machines, see docs/optimization.md: keep this loop and
replace evaluate() by a map over a distributed engine.
"""
import argparse
import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from xml.sax.saxutils import escape, quoteattr


def read_declaration(path):
    """[(name, count)] in file order, and the declaration's name."""
    root = ET.parse(path).getroot()
    if root.tag != 'SetplayDeclaration':
        raise SystemExit(f'{path}: not a SetplayDeclaration')
    name = (root.findtext('Name') or '').strip()
    params = []
    for p in root.iter('Parameter'):
        params.append((p.get('Name'), int(p.get('Count'))))
    return name, params


def read_definition(path, params):
    """The definition's values in declaration order, as one vector."""
    root = ET.parse(path).getroot()
    values = {}
    for p in root.iter('Parameter'):
        values[p.get('Name')] = [float(v.text) for v in p.findall('Value')]
    x = []
    for name, count in params:
        v = values.get(name)
        if v is None or len(v) != count:
            raise SystemExit(f'{path}: parameter {name} needs {count} values')
        x.extend(v)
    return x


def write_definition(path, name, params, x):
    """A SetplayDefinition in listing 3.2's layout."""
    lines = ['<?xml version="1.0"?>', '<SetplayDefinition>', f'  <Name>{escape(name)}</Name>', '  <Parameters>']
    k = 0
    for pname, count in params:
        lines.append(f'    <Parameter Name={quoteattr(pname)}>')
        for v in x[k:k + count]:
            lines.append(f'      <Value>{repr(float(v))}</Value>')
        lines.append('    </Parameter>')
        k += count
    lines += ['  </Parameters>', '</SetplayDefinition>', '']
    with open(path, 'w') as f:
        f.write('\n'.join(lines))


def evaluate(args, definition):
    """Mean fitness (eq. 4.2) of one definition, from nao3d's JSON."""
    cmd = [args.nao3d, 'trial', 'kickoff', '--declaration', args.declaration, '--definition', definition,
           '--trials', str(args.trials), '--servers', str(args.servers), '--json'] + args.trial_arg
    out = subprocess.run(cmd, stdout=subprocess.PIPE, text=True)
    if out.returncode != 0:
        raise SystemExit(f'nao3d failed ({out.returncode}) on {definition}: {" ".join(cmd)}')
    doc = json.loads(out.stdout)
    return doc['fitness'], doc.get('seconds_per_trial')


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--declaration', required=True)
    ap.add_argument('--start', help='initial definition (default: all zeros, the deltas of the base model)')
    ap.add_argument('--sigma', type=float, default=0.3, help='initial step size')
    ap.add_argument('--popsize', type=int, default=None, help='samples a generation (thesis: 10)')
    ap.add_argument('--generations', type=int, default=10)
    ap.add_argument('--trials', type=int, default=20, help='attempts a sample (thesis: 90)')
    ap.add_argument('--servers', type=int, default=1)
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--out', required=True)
    ap.add_argument('--nao3d', default=os.path.join(os.path.dirname(__file__), '..', 'target', 'release', 'nao3d'))
    ap.add_argument('--trial-arg', action='append', default=[],
                    help='extra argument for nao3d trial (repeat), e.g. --trial-arg=--max-time --trial-arg=10')
    args = ap.parse_args()
    try:
        import cma
    except ImportError:
        raise SystemExit('needs pycma: pip install cma')
    name, params = read_declaration(args.declaration)
    if not params:
        raise SystemExit(f'{args.declaration}: declares no parameters')
    dim = sum(c for _, c in params)
    x0 = read_definition(args.start, params) if args.start else [0.0] * dim
    os.makedirs(args.out, exist_ok=True)
    opts = {'seed': args.seed, 'maxiter': args.generations, 'verbose': -9}
    if args.popsize:
        opts['popsize'] = args.popsize
    es = cma.CMAEvolutionStrategy(x0, args.sigma, opts)
    best = None
    log = open(os.path.join(args.out, 'log.jsonl'), 'a')
    gen = 0
    while not es.stop():
        xs = es.ask()
        losses = []
        for k, x in enumerate(xs):
            path = os.path.join(args.out, f'gen{gen:04d}-{k:02d}.definition.xml')
            write_definition(path, name, params, x)
            fit, per_trial = evaluate(args, path)
            losses.append(-fit['mean'])
            log.write(json.dumps({'generation': gen, 'sample': k, 'mean': fit['mean'], 'sd': fit['sd'],
                                  'n': fit['n'], 'seconds_per_trial': per_trial, 'file': path}) + '\n')
            log.flush()
            if best is None or fit['mean'] > best[0]:
                best = (fit['mean'], list(x))
                write_definition(os.path.join(args.out, 'best.definition.xml'), name, params, x)
            print(f'gen {gen} sample {k}: mean {fit["mean"]:.4f} sd {fit["sd"]:.4f} '
                  f'(best {best[0]:.4f})', flush=True)
        es.tell(xs, losses)
        gen += 1
    print(f'stopped: {es.stop()}; best mean fitness {best[0]:.4f} in {args.out}/best.definition.xml')


if __name__ == '__main__':
    main()
