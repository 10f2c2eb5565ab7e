#!/usr/bin/env python3
"""CMA-ES (pycma) over the long keyframe kick, scored by `nao3d bench kick
--json` (issue 7). A sample is the motion genome of tools/kick_long_gen.py
plus the ball place of the approach (long_dist_to_ball,
long_rel_desired_pos_y in params/kick.toml); it becomes a data folder
(links to the worktree's files, its own motions/kick_long.toml and
params/kick.toml) and is scored by N kicks:

  fitness = mean travel + HEIGHT_GAIN (--height-gain, 5) * mean max ball height
            + --launch-gain (0) * mean launch speed (the bench's launch_mps)
            + --foot-gain (0) * median foot speed at the kick (foot_mps)
            - FALL_PENALTY (--fall-penalty, 6 m) * falls / N
            - --dir-weight (0.1) * median |direction error|
            - --loft-weight (0) * |median launch elevation - --loft-target (28 deg)|

(the height term rewarded session 3's lofted kick; the launch speed is the
kick's own, less noisy than the travel: live, travel ~ 1 s x launch speed.
The ball place's distance gene is kept >= 0.09 m: nearer, the approach walks
into the ball before the kick starts, which the bench counts as travel; live,
0.06 and 0.08 dribbled)

  tools/cma_kick.py --type 0 --trials 3 --generations 30 --out /tmp/kk/run1
  tools/cma_kick.py --type 1 --base type0.json --start type0.json ...   # type 1's overrides
  tools/cma_kick.py --eval genome.json --type 0 --trials 4 --out /tmp/kk/probe  # one genome

Writes --out/log.jsonl (one line a sample), --out/best.json (the best
genome so far) and --out/mean.json (the search distribution's mean, which
a noisy score makes the better pick to re-measure). Dev tool: it only runs nao3d commands.
"""
import argparse, json, math, os, re, statistics, subprocess, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import kick_long_gen as gen

FALL_PENALTY = 6.0
HEIGHT_GAIN = 5.0
# the launch elevation (deg) that gives a launch speed its longest travel
# on the live server (`nao3d bench ball`, docs/BENCHMARKS.md session 12)
LOFT_TARGET = 28.0
BALL = ["long_dist_to_ball", "long_rel_desired_pos_y", "long_kick_angle_deg"]
BALL_X0, BALL_LO, BALL_HI = [0.11, 0.02, 0.0], [0.09, -0.08, -15.0], [0.2, 0.08, 30.0]


def ball_bounds(kind):
    """The ball genes' lower and upper bounds for a motion kind: the step-in
    stands farther back (kick_long_gen.STEPIN_BALL_HI), the run-up and the
    walk-in (which walks its run-up first) farther still (RUNUP_BALL_HI)."""
    hi = list(BALL_HI)
    if kind in ("stepin", "stepin_roll"):
        hi[0] = gen.STEPIN_BALL_HI
    if kind in ("runup", "walkin"):
        hi[0] = gen.RUNUP_BALL_HI
    return list(BALL_LO), hi


def type_block(text, robot_type):
    """Where `text` (a params file)'s [type.N] block lies: the end of its
    header line and the start of the next table (or the text's end);
    None without one."""
    m = re.search(rf"(?m)^\[type\.{robot_type}\]\s*$", text)
    if not m:
        return None
    end = re.compile(r"(?m)^\[").search(text, m.end())
    return m.end(), end.start() if end else len(text)


def with_type_values(text, robot_type, values):
    """`text` (a params file) with `values` set in its [type.N] block: the
    block's own lines of those names replaced, or a new block appended (a
    second [type.N] header is a TOML error)."""
    lines = [f"{name} = {v:.4f}" for name, v in values.items()]
    span = type_block(text, robot_type)
    if span is None:
        return text + f"\n[type.{robot_type}]\n" + "".join(l + "\n" for l in lines)
    start, end = span
    block = "".join(l for l in text[start:end].splitlines(keepends=True)
                    if l.split("=")[0].strip() not in values)
    return text[:start] + "\n" + "\n".join(lines) + block + text[end:]


def type_block_names(text, robot_type):
    """The field names `text` (a params file) sets in its [type.N] block."""
    span = type_block(text, robot_type)
    if span is None:
        return set()
    return {l.split("=")[0].strip() for l in text[span[0]:span[1]].splitlines()
            if "=" in l and not l.lstrip().startswith("#")}


def make_data(root, folder, x, base=None, robot_type=0, kick_toml=None, kind="chamber"):
    """A data folder for genome x; with `base` (the type-0 genome), x is
    robot_type's override: frame overrides and a [type.N] ball place."""
    os.makedirs(f"{folder}/motions", exist_ok=True)
    os.makedirs(f"{folder}/params", exist_ok=True)
    for d in ("formations", "setplays"):
        if not os.path.exists(f"{folder}/{d}"):
            os.symlink(f"{root}/{d}", f"{folder}/{d}")
    for sub, own in (("params", "kick.toml"), ("motions", "kick_long.toml")):
        for f in os.listdir(f"{root}/{sub}"):
            # a type's own long-kick file (motions/kick_long.typeN.toml)
            # would play in place of the searched motion: left out
            if f != own and not f.startswith("kick_long.type") \
                    and not os.path.exists(f"{folder}/{sub}/{f}"):
                os.symlink(f"{root}/{sub}/{f}", f"{folder}/{sub}/{f}")
    n = len(gen.KINDS[kind][0])
    with open(f"{folder}/motions/kick_long.toml", "w") as fh:
        if base is None:
            fh.write(gen.toml(x[:n], kind=kind))
        else:
            fh.write(gen.toml(base[:n], None, {robot_type: x[:n]}, kind=kind))
    text = kick_toml if kick_toml is not None else open(f"{root}/params/kick.toml").read()
    ball = [min(max(v, lo), hi) for v, lo, hi in zip(x[n:], *ball_bounds(kind))]
    if base is None:
        for name, v in zip(BALL, ball):
            text = re.sub(rf"(?m)^{name} = .*$", f"{name} = {v:.4f}", text, count=1)
        # a [type.N] block that sets a ball gene of its own would override
        # the default just written: the searched value goes there too
        own = {n: v for n, v in zip(BALL, ball) if n in type_block_names(text, robot_type)}
        if own:
            text = with_type_values(text, robot_type, own)
    else:
        text = with_type_values(text, robot_type, dict(zip(BALL, ball)))
    with open(f"{folder}/params/kick.toml", "w") as fh:
        fh.write(text)


def score(report, trials, height_gain=HEIGHT_GAIN, fall_penalty=FALL_PENALTY, dir_weight=0.1,
          launch_gain=0.0, use_median=False, foot_gain=0.0, spread_weight=0.0,
          loft_weight=0.0, loft_target=LOFT_TARGET):
    rows = report["rows"]
    launch = [r["values"][7] for r in rows if len(r["values"]) > 7]
    travel = [r["values"][0] for r in rows]
    falls = sum(r["values"][4] for r in rows)
    height = [r["values"][5] for r in rows]
    d = report["settings"].get("median_abs_dir_err_deg") or 30.0
    n = max(len(travel), 1)
    mean = sum(travel) / n
    # the median travel: one lucky or mis-hit kick of 4 moves it less
    typical = statistics.median(travel) if travel and use_median else mean
    f = typical + height_gain * sum(height) / n - fall_penalty * falls / max(trials, 1) - dir_weight * d
    f += launch_gain * sum(launch) / max(len(launch), 1)
    foot = [r["values"][8] for r in rows if len(r["values"]) > 8]
    if foot and foot_gain:
        f += foot_gain * statistics.median(foot)
    # --spread-weight: a strike whose travel swings between a lofted and a
    # driven kick with the ball's place scores lower than an even one
    if spread_weight and len(travel) > 1:
        f -= spread_weight * statistics.pstdev(travel)
    # --loft-weight: the launch's elevation (the bench's
    # launch_elevation_deg) toward the loft the ball's flight pays most for
    # (`nao3d bench ball`: 25-35 deg), so that a search leaves the flat
    # strikes' basin for the lofted one even where the travel first drops
    elevation = column(report, "launch_elevation_deg")
    if loft_weight and elevation:
        f -= loft_weight * abs(statistics.median(elevation) - loft_target)
    return f, mean, falls, max(height, default=0.0)


def column(report, key):
    """The non-null values of a bench report's column `key` ([] without
    that column)."""
    cols = report.get("columns", [])
    if key not in cols:
        return []
    i = cols.index(key)
    return [r["values"][i] for r in report["rows"]
            if len(r["values"]) > i and r["values"][i] is not None]


def speeds(report):
    """The median launch and foot speeds (m/s) and launch elevation (deg)
    of a bench report's kicks (its launch_mps, foot_mps and
    launch_elevation_deg columns; None without them): logged with each
    sample, so a search's fastest strike can be read off its log."""
    out = {}
    for key in ("launch_mps", "foot_mps", "launch_elevation_deg"):
        vals = column(report, key)
        out[key] = statistics.median(vals) if vals else None
    return out


def parse_param_genes(text):
    """--param-genes "name:lo:hi:start,...": (name, lo, hi, start) each, for
    params/kick.toml fields searched with the motion (the run-up's)."""
    out = []
    for item in filter(None, (text or "").split(",")):
        name, lo, hi, start = item.split(":")
        out.append((name, float(lo), float(hi), float(start)))
    return out


def write_param_genes(folder, robot_type, specs, values):
    """The searched params/kick.toml fields `specs` (parse_param_genes) at
    `values` (clipped to their bounds) into the [type.N] block of
    folder's params/kick.toml."""
    if not specs:
        return
    path = f"{folder}/params/kick.toml"
    text = open(path).read()
    vals = {name: min(max(v, lo), hi) for (name, lo, hi, _), v in zip(specs, values)}
    with open(path, "w") as fh:
        fh.write(with_type_values(text, robot_type, vals))


def merged_report(reports):
    """One bench report of several (`--kick long,long@90`: one bench run a
    kick): their rows together, and the settings score() reads over all of
    them (the median |direction error|, None without one, as the bench's)."""
    merged = {"columns": reports[0]["columns"] if reports else [],
              "rows": [r for rep in reports for r in rep["rows"]]}
    dirs = [abs(v) for v in column(merged, "dir_err_deg")
            if isinstance(v, (int, float)) and math.isfinite(v)]
    merged["settings"] = {"median_abs_dir_err_deg": statistics.median(dirs) if dirs else None}
    return merged


def gene_stds(text, free_names):
    """--stds "name:factor,...": pycma's CMA_stds for the free genes (in
    --free's order), 1 for a gene not named: a gene whose useful steps are
    much smaller than its bounds (the ball's distance: mm in a 0.31 m
    range) searched at a fraction of --sigma. Unknown or non-free names are
    errors."""
    factors = {n: 1.0 for n in free_names}
    for item in filter(None, (text or "").split(",")):
        name, f = item.split(":")
        if name not in factors:
            raise ValueError(f"--stds: {name} is not a free gene")
        factors[name] = float(f)
    return [factors[n] for n in free_names]


def jitter_offsets(jitter):
    """The ball-distance offsets (m) of --ball-jitter J: -J, 0, +J (only 0
    without a jitter)."""
    return [-jitter, 0.0, jitter] if jitter else [0.0]


def with_ball_offset(x, kind, offset):
    """Genome x with its long_dist_to_ball gene (the first ball gene,
    after the kind's motion genes) moved by `offset` m; the rest unchanged:
    --ball-jitter scores a strike at the ball's place and a few mm either
    side (session 9: the approach leaves the true place with an sd of 3-5
    mm, and 2-3 mm decide a lofted from a driven kick)."""
    n = len(gen.KINDS[kind][0])
    out = list(x)
    out[n] += offset
    return out


def free_indices(names, free, param_names=()):
    """The searched coordinates of genome `names`: every one without --free,
    else --free's names, and always the --param-genes fields (`param_names`):
    naming them in --param-genes asks for their search. An unknown name is
    an error that says which."""
    if not free:
        return list(range(len(names)))
    wanted = [n for n in free.split(",") if n]
    wanted += [n for n in param_names if n not in wanted]
    unknown = [n for n in wanted if n not in names]
    if unknown:
        raise SystemExit(f"--free: no gene {', '.join(unknown)} in this genome")
    return [names.index(n) for n in wanted]


def kicks_of(kick):
    """The kicks of --kick: one ("long", "pass:5@45") or several, comma-separated."""
    return [k.strip() for k in kick.split(",") if k.strip()]


def run(nao3d, args, folder, x, base):
    """`nao3d bench kick --json` on a data folder for genome x: its stdout
    (with several kicks in --kick, one run each and their merged_report)."""
    specs = getattr(args, "param_specs", [])
    n = len(gen.KINDS[args.kind][0]) + len(BALL)
    outs = []
    for offset in jitter_offsets(getattr(args, "ball_jitter", 0.0)):
        xo = with_ball_offset(x, args.kind, offset)
        make_data(args.root, folder, xo, base, args.type, args.kick_toml, args.kind)
        write_param_genes(folder, args.type, specs, xo[n:n + len(specs)])
        for kick in kicks_of(args.kick):
            cmd = [nao3d, "bench", "kick", "--type", str(args.type), "--kick", kick,
                   "--trials", str(args.trials), "--servers", str(args.servers), "--json", "--data", folder]
            outs.append(subprocess.run(cmd, capture_output=True, text=True, timeout=600).stdout)
    if len(outs) == 1:
        return outs[0]
    return json.dumps(merged_report([json.loads(o.strip().splitlines()[-1]) for o in outs]))


def main():
    import cma  # pip's cma: only the search needs it, the tests do not

    a = argparse.ArgumentParser()
    a.add_argument("--type", type=int, default=0)
    a.add_argument("--kick", default="long",
                   help="the kick bench's --kick; several comma-separated (long,long@90): "
                        "--trials kicks of each, scored together")
    a.add_argument("--trials", type=int, default=3)
    a.add_argument("--generations", type=int, default=30)
    a.add_argument("--popsize", type=int, default=8)
    a.add_argument("--sigma", type=float, default=0.2)
    a.add_argument("--start", help="JSON genome to start from")
    a.add_argument("--base", help="JSON type-0 genome: optimize --type's overrides over it")
    a.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    a.add_argument("--nao3d", default=None)
    a.add_argument("--out", required=True)
    a.add_argument("--eval", help="JSON genome: score it once (--trials kicks) and print the rows")
    a.add_argument("--servers", type=int, default=1)
    a.add_argument("--free", help="comma-separated gene names to search; the rest stay at --start")
    a.add_argument("--height-gain", type=float, default=HEIGHT_GAIN,
                   help="score per metre of mean max ball height (0: travel only)")
    a.add_argument("--fall-penalty", type=float, default=FALL_PENALTY,
                   help="score lost per fall rate (m)")
    a.add_argument("--launch-gain", type=float, default=0.0,
                   help="score per m/s of mean launch speed (the bench's launch_mps: the kick's "
                        "own speed, less noisy than the travel)")
    a.add_argument("--foot-gain", type=float, default=0.0,
                   help="score per m/s of the median foot speed at the kick (the bench's foot_mps: "
                        "with a large gain and no fall penalty, how fast the motion can swing the foot)")
    a.add_argument("--loft-weight", type=float, default=0.0,
                   help="score lost per degree of the median launch elevation off --loft-target")
    a.add_argument("--loft-target", type=float, default=LOFT_TARGET,
                   help="deg: the launch elevation --loft-weight pulls toward")
    a.add_argument("--dir-weight", type=float, default=0.1,
                   help="score lost per degree of median direction error")
    a.add_argument("--kind", default="chamber", choices=sorted(gen.KINDS),
                   help="the motion's genome (kick_long_gen.KINDS)")
    a.add_argument("--median", action="store_true",
                   help="score the median travel, not the mean")
    a.add_argument("--reeval", action="store_true",
                   help="re-measure the incumbent every generation; its score is the mean of "
                        "all its measures (a lucky first measure does not stay best)")
    a.add_argument("--ball-jitter", type=float, default=0.0,
                   help="m: score each genome at long_dist_to_ball -J, +0 and +J (--trials kicks "
                        "each), so a strike that keeps its travel over the approach's spread wins")
    a.add_argument("--spread-weight", type=float, default=0.0,
                   help="score lost per metre of the travel's standard deviation over all its kicks")
    a.add_argument("--stds", help="name:factor,... : a free gene's step as a fraction of --sigma "
                   "(pycma's CMA_stds; 1 for the others)")
    a.add_argument("--params-file", help="the run's params/kick.toml (default: the worktree's)")
    a.add_argument("--param-genes", help="name:lo:hi:start,... : params/kick.toml fields searched "
                   "with the motion, after the ball genes, written into [type.N]")
    args = a.parse_args()
    nao3d = args.nao3d or f"{args.root}/target/release/nao3d"
    # the run's params/kick.toml, read once: edits to the worktree's file
    # during a run must not change (or break) its evaluations
    args.kick_toml = open(args.params_file or f"{args.root}/params/kick.toml").read()
    args.param_specs = parse_param_genes(args.param_genes)
    os.makedirs(args.out, exist_ok=True)
    knames, kx0, klo, khi = gen.KINDS[args.kind][:4]
    blo, bhi = ball_bounds(args.kind)
    specs = args.param_specs
    lo = klo + blo + [s[1] for s in specs]
    hi = khi + bhi + [s[2] for s in specs]
    x0 = json.loads(open(args.start).read()) if args.start else kx0 + BALL_X0
    x0 = list(x0) + [s[3] for s in specs][max(0, len(x0) - len(knames) - len(BALL)):]
    base = json.loads(open(args.base).read()) if args.base else None

    def scored(report):
        """score() of a bench report with this run's weights."""
        runs = len(kicks_of(args.kick)) * len(jitter_offsets(args.ball_jitter))
        return score(report, args.trials * runs, args.height_gain, args.fall_penalty, args.dir_weight,
                     args.launch_gain, args.median, args.foot_gain, args.spread_weight,
                     args.loft_weight, args.loft_target)
    if args.eval:
        x = json.loads(open(args.eval).read())
        out = run(nao3d, args, f"{args.out}/eval", x, base)
        report = json.loads(out.strip().splitlines()[-1])
        for r in report["rows"]:
            print(" ".join(f"{c}={v:.3f}" if isinstance(v, float) else f"{c}={v}"
                           for c, v in zip(report["columns"], r["values"])))
        print("score %.3f mean %.3f falls %d max_z %.3f" % scored(report))
        return
    # search in [0, 1] per free coordinate
    names = knames + BALL + [s[0] for s in specs]
    free = free_indices(names, args.free, [s[0] for s in specs])
    to_u = lambda x: [(x[i] - lo[i]) / (hi[i] - lo[i]) for i in free]

    def to_x(u):
        x = list(x0)
        for i, v in zip(free, u):
            x[i] = lo[i] + min(max(v, 0.0), 1.0) * (hi[i] - lo[i])
        return x
    opts = {"popsize": args.popsize, "bounds": [0, 1], "verbose": -9}
    if args.stds:
        opts["CMA_stds"] = gene_stds(args.stds, [names[i] for i in free])
    es = cma.CMAEvolutionStrategy(to_u(x0), args.sigma, opts)
    best = (-1e9, None)
    best_scores = []
    failures = 0
    log = open(f"{args.out}/log.jsonl", "a")

    last = {}

    def evaluate(x, folder):
        nonlocal failures
        last.clear()
        try:
            out = run(nao3d, args, folder, x, base)
            report = json.loads(out.strip().splitlines()[-1])
            r = scored(report)
            last.update(speeds(report))
        except Exception as e:  # a failed run scores as the worst
            print("failed:", e, file=sys.stderr)
            failures += 1
            if failures >= 5:
                sys.exit("5 failed evaluations in a row: stopping")
            return -10.0, 0.0, args.trials, 0.0
        failures = 0
        return r

    for g in range(args.generations):
        if args.reeval and best[1] is not None:
            f, mean, falls, z = evaluate(best[1], f"{args.out}/best")
            best_scores.append(f)
            best = (sum(best_scores) / len(best_scores), best[1])
            log.write(json.dumps(dict(gen=g, k="best", f=f, avg=best[0], mean=mean, falls=falls,
                                      z=z, **last, x=best[1])) + "\n")
        us = es.ask()
        fs = []
        for k, u in enumerate(us):
            x = to_x(u)
            f, mean, falls, z = evaluate(x, f"{args.out}/s{k}")
            fs.append(-f)
            log.write(json.dumps(dict(gen=g, k=k, f=f, mean=mean, falls=falls, z=z, **last, x=x)) + "\n")
            log.flush()
            if f > best[0]:
                best = (f, x)
                best_scores = [f]
                open(f"{args.out}/best.json", "w").write(json.dumps(x))
        es.tell(us, fs)
        # the distribution's mean: a noisy score's best sample is partly
        # luck, the mean is what a re-measure should confirm
        open(f"{args.out}/mean.json", "w").write(json.dumps(to_x(es.result.xfavorite)))
        print(f"gen {g}: best {-min(fs):.3f} incumbent {best[0]:.3f} ({len(best_scores)} measures)",
              flush=True)


if __name__ == "__main__":
    main()
