#!/usr/bin/env python3
"""CMA-ES over a get-up motion's values, scored by `nao3d bench getup`.

A dev loop (issue 5): it only calls `nao3d bench getup --json`, never the
server itself. The motion file is rewritten from SPACE (frame name, key,
start, low, high; key "duration" or a joint name as in motions/*.toml) on
top of the base file, and each candidate is run once per robot type.
Fitness per trial: the time from lying to stable standing when it stood up,
else 5 s plus a penalty for how low the torso stayed; the mean over types.

    tools/getup_cma.py --side front --types 0,1,2,3,4 --evals 300 \
        --work /tmp/gu-front --spec front

The best candidate is kept in WORK/best.json and WORK/motions/.

Per type (session 3's way): --override-type T searches that type's
[[frame.override]]s; --spec front_dur/back_dur retimes a working rise (the
durations only; back_end: the face-up rise's rise and stand frames only);
--start-type K seeds the search with type K's values (a
rise that works for another type); --also front:1 scores extra trials on
another side with the same files (type 3's face-down rise ends in the back
rise). Use 2-3 --trials: one-trial searches overfit. --direct (face down)
scores a rise that goes over the head onto the back (the bench's
max_forward_z over 0) worse than any that stays face down, standing or not:
a search for a direct rise where the somersault plus the back rise is a
local optimum (types 1 and 3). The emitted file keeps the base file's
comment header (the lines before the first key); comments further down are
not kept.
"""
import argparse, copy, json, os, shutil, subprocess, sys, tomllib

import cma

SPECS = {
    "front": [
        ("tuck", "duration", 0.2, 0.08, 0.4),
        ("tuck", "shoulder_pitch", 45, -30, 110),
        ("tuck", "hip_pitch", 100, 40, 100),
        ("tuck", "knee_pitch", -130, -130, -60),
        ("tuck", "ankle_pitch", 75, 0, 75),
        ("frog", "duration", 0.06, 0.02, 0.3),
        ("frog", "hip_roll", 45, 0, 45),
        ("frog", "ankle_roll", -45, -45, 0),
        ("frog", "hip_yaw_pitch", -60, -90, 0),
        ("spread", "duration", 0.14, 0.02, 0.3),
        ("spread", "hip_yaw_pitch", -90, -90, 0),
        ("spread", "knee_pitch", -100, -130, -40),
        ("spread", "ankle_pitch", -45, -45, 75),
        ("spread", "ankle_roll", -25, -45, 25),
        ("push", "duration", 0.1, 0.02, 0.3),
        ("push", "shoulder_pitch", 0, -60, 60),
        ("gather", "duration", 0.06, 0.02, 0.3),
        ("gather", "hip_yaw_pitch", -60, -90, 0),
        ("gather", "knee_pitch", -120, -130, -60),
        ("gather", "ankle_pitch", 45, -45, 75),
        ("squat", "duration", 0.22, 0.06, 0.4),
        ("squat", "hip_pitch", 100, 40, 100),
        ("squat", "knee_pitch", -130, -130, -60),
        ("squat", "ankle_pitch", 45, -20, 75),
        ("squat", "hip_roll", 45, 0, 45),
        ("squat", "ankle_roll", -45, -45, 0),
        ("squat", "hip_yaw_pitch", -60, -90, 0),
        ("squat", "shoulder_pitch", 0, -90, 90),
        ("rise", "duration", 0.54, 0.2, 0.8),
        ("rise", "hip_pitch", 28, 0, 60),
        ("rise", "knee_pitch", -46, -90, -20),
        ("rise", "ankle_pitch", 31, 0, 60),
    ],
    # roll_side.toml (played for --side left; mirrored for the right side)
    "roll": [
        ("reach_forward", "duration", 0.3, 0.1, 0.6),
        ("reach_forward", "right_shoulder_pitch", 0, -120, 120),
        ("reach_forward", "right_shoulder_roll", -30, -95, 0),
        ("reach_forward", "left_shoulder_pitch", -90, -120, 120),
        ("reach_forward", "right_hip_pitch", 60, -25, 100),
        ("reach_forward", "right_hip_roll", -20, -45, 25),
        ("reach_forward", "right_knee_pitch", -60, -130, 0),
        ("reach_forward", "left_hip_pitch", 0, -25, 100),
        ("reach_forward", "hip_yaw_pitch", 0, -90, 0),
        ("tip_over", "duration", 0.3, 0.1, 0.6),
        ("tip_over", "right_shoulder_pitch", -40, -120, 120),
        ("tip_over", "right_shoulder_roll", -1, -95, 0),
        ("tip_over", "right_hip_roll", 0, -45, 25),
        ("flatten", "duration", 0.3, 0.1, 0.6),
    ],
    "back": [
        ("flat", "duration", 0.2, 0.04, 0.4),
        ("wait", "duration", 0.24, 0.02, 0.4),
        ("swing", "duration", 0.2, 0.06, 0.4),
        ("swing", "shoulder_pitch", 0, -120, 90),
        ("swing", "hip_pitch", 100, 0, 100),
        ("fold", "duration", 0.3, 0.06, 0.5),
        ("fold", "hip_yaw_pitch", -90, -90, 0),
        ("fold", "hip_pitch", 100, 0, 100),
        ("fold", "hip_roll", 32, 0, 45),
        ("fold", "knee_pitch", -123, -130, -40),
        ("fold", "ankle_pitch", -45, -45, 75),
        ("fold", "shoulder_pitch", 0, -120, 90),
        ("rise", "duration", 0.46, 0.1, 0.8),
        ("rise", "hip_yaw_pitch", 0, -90, 0),
        ("rise", "hip_pitch", 35, 0, 100),
        ("rise", "knee_pitch", -70, -130, -20),
        ("rise", "ankle_pitch", 35, -20, 75),
        ("rise", "shoulder_pitch", 0, -120, 90),
        ("stand", "duration", 0.3, 0.1, 0.8),
        ("stand", "hip_pitch", 28, 0, 60),
        ("stand", "knee_pitch", -46, -90, -20),
        ("stand", "ankle_pitch", 31, 0, 60),
    ],
}


# the durations alone (a search that keeps a working motion's poses and only
# retimes it: 6-8 values instead of 20-30)
for _side in ("front", "back"):
    SPECS[_side + "_dur"] = [s for s in SPECS[_side] if s[1] == "duration"]
# the end of the face-up rise only (rise and stand): a rise that gets up but
# tips back over in its stand (type 1)
SPECS["back_end"] = [s for s in SPECS["back"] if s[0] in ("rise", "stand")]


def fmt(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return "%.3f" % v if isinstance(v, float) else str(v)
    return json.dumps(v)


def emit(motion):
    """TOML text of a motion dict (the subset motions/*.toml use)."""
    out = []
    for k, v in motion.items():
        if k not in ("frame", "abort"):
            out.append(f"{k} = {fmt(v)}")
    for a in motion.get("abort", []):
        out.append("\n[[abort]]")
        out += [f"{k} = {fmt(v)}" for k, v in a.items()]
    for f in motion["frame"]:
        out.append("\n[[frame]]")
        for k, v in f.items():
            if k == "joints":
                body = ", ".join(f"{j} = {x:.1f}" for j, x in v.items())
                out.append(f"joints = {{ {body} }}")
            elif k != "override":
                out.append(f"{k} = {fmt(v)}")
        for o in f.get("override", []):
            out.append("[[frame.override]]")
            for k, v in o.items():
                if k == "joints":
                    body = ", ".join(f"{j} = {x:.1f}" for j, x in v.items())
                    out.append(f"joints = {{ {body} }}")
                else:
                    out.append(f"{k} = {json.dumps(v) if isinstance(v, list) else fmt(v)}")
    return "\n".join(out) + "\n"


def header(text):
    """The comment lines (and blank lines) before a TOML text's first key."""
    out = []
    for line in text.splitlines():
        if line.strip() and not line.lstrip().startswith("#"):
            break
        out.append(line)
    return "\n".join(out).rstrip() + "\n" if any(out) else ""


def trial_score(v, direct):
    """Fitness of one bench row (GETUP_COLUMNS values; lower is better)."""
    over = direct and len(v) > 6 and (v[6] if v[6] is not None else -1.0) > 0.0
    if over:
        # 8-10: worse than failing face down (5-9.5), graded by how far over
        return 8.0 + 2.0 * max(0.0, min(1.0, v[6]))
    if v[0] == 1.0:
        return v[1]
    if direct and len(v) > 7:
        # stayed face down and failed: how near upright it came (a headstand
        # is high but not upright), 5-9
        return 5.0 + 2.0 * (1.0 - max(-1.0, min(1.0, v[7])))
    return 5.0 + 10.0 * max(0.0, 0.45 - (v[4] or 0.0))


def apply(base, space, p, override_type=None):
    """The base motion with the values `p`; with `override_type`, as a
    [[frame.override]] for that type only (replacing one it had)."""
    m = copy.deepcopy(base)
    frames = {f.get("name"): f for f in m["frame"]}
    for (frame, key, _, _, _), v in zip(space, p):
        f = frames[frame]
        if override_type is not None:
            overrides = f.setdefault("override", [])
            o = next((o for o in overrides if o.get("types") == [override_type]), None)
            if o is None:
                o = {"types": [override_type]}
                overrides.append(o)
            f = o
        if key == "duration":
            f["duration"] = round(v, 3)
        else:
            f.setdefault("joints", {})[key] = round(v, 1)
    return m


def start_values(base, space, override_type):
    """Where the search starts: the value the type plays now."""
    frames = {f.get("name"): f for f in base["frame"]}
    out = []
    for frame, key, x0, _, _ in space:
        f = frames[frame]
        v = f.get("duration") if key == "duration" else f.get("joints", {}).get(key, x0)
        for o in f.get("override", []):
            if override_type in o.get("types", []):
                v = o.get("duration", v) if key == "duration" else o.get("joints", {}).get(key, v)
        out.append(v)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--side", required=True, choices=["front", "back", "left"])
    ap.add_argument("--spec", default=None)
    ap.add_argument("--types", default="0,1,2,3,4")
    ap.add_argument("--evals", type=int, default=200)
    ap.add_argument("--work", required=True)
    ap.add_argument("--data", default=".")
    ap.add_argument("--bin", default="target/release/nao3d")
    ap.add_argument("--limit", type=float, default=4.0)
    ap.add_argument("--sigma", type=float, default=0.15)
    ap.add_argument("--popsize", type=int, default=10)
    ap.add_argument("--override-type", type=int, default=None,
                    help="search [[frame.override]]s for this type only (implies --types T)")
    ap.add_argument("--trials", type=int, default=1)
    ap.add_argument("--start-type", type=int, default=None,
                    help="start from the values this type plays (default: the searched type's)")
    ap.add_argument("--direct", action="store_true",
                    help="face down: score going over the head onto the back worst")
    ap.add_argument("--also", default="",
                    help="extra sides scored with the same files, SIDE:TRIALS,... (a type-3 "
                         "front rise that passes through lying face up also needs the back's)")
    a = ap.parse_args()
    space = SPECS[a.spec or ("roll" if a.side == "left" else a.side)]
    if a.popsize <= 0:
        a.popsize = 4 + int(3 * __import__("math").log(len(space)))
    name = "roll_side.toml" if a.side == "left" else f"getup_{a.side}.toml"
    os.makedirs(a.work, exist_ok=True)
    for d in ("params", "formations", "motions"):
        if not os.path.exists(os.path.join(a.work, d)):
            shutil.copytree(os.path.join(a.data, d), os.path.join(a.work, d))
    base_path = os.path.join(a.work, "base_" + name)
    if not os.path.exists(base_path):
        shutil.copy(os.path.join(a.work, "motions", name), base_path)
    with open(base_path, "rb") as fh:
        base = tomllib.load(fh)
    with open(base_path) as fh:
        head = header(fh.read())
    types = [int(t) for t in a.types.split(",")]
    if a.override_type is not None:
        types = [a.override_type]
    log = open(os.path.join(a.work, "search.log"), "a")
    lo = [s[3] for s in space]
    hi = [s[4] for s in space]
    enc = lambda p: [(v - l) / (h - l) for v, l, h in zip(p, lo, hi)]
    dec = lambda x: [l + min(1, max(0, v)) * (h - l) for v, l, h in zip(x, lo, hi)]
    p0 = start_values(base, space,
                      a.start_type if a.start_type is not None else a.override_type)
    best_path = os.path.join(a.work, "best.json")
    if os.path.exists(best_path):
        p0 = json.load(open(best_path))["p"]

    def score(p):
        with open(os.path.join(a.work, "motions", name), "w") as fh:
            fh.write(head + emit(apply(base, space, p, a.override_type)))
        total, rows = 0.0, []
        runs = [(a.side, a.trials)] + [(x.split(":")[0], int(x.split(":")[1]))
                                       for x in a.also.split(",") if x]
        for t, (side, trials) in ((t, r) for t in types for r in runs):
            r = subprocess.run([a.bin, "bench", "getup", "--type", str(t), "--side", side,
                                "--trials", str(trials), "--limit", str(a.limit), "--json",
                                "--data", a.work], capture_output=True, text=True, timeout=300)
            try:
                vs = [row["values"] for row in json.loads(r.stdout)["rows"]]
            except Exception:
                print("bench failed:", r.stderr[-500:], file=log, flush=True)
                return 1e3, []
            for v in vs:
                rows.append(v)
                total += trial_score(v, a.direct and side == "front")
        return total / max(1, len(rows)), rows

    es = cma.CMAEvolutionStrategy(enc(p0), a.sigma,
                                  {"bounds": [0, 1], "popsize": a.popsize, "verbose": -9})
    fb, n = 1e9, 0
    if os.path.exists(best_path):
        fb = json.load(open(best_path)).get("f", 1e9)
    while n < a.evals:
        xs = es.ask()
        fs = []
        for x in xs:
            p = dec(x)
            f, rows = score(p)
            fs.append(f)
            n += 1
            ok = "".join(("v" if len(r) > 6 and r[6] > 0.0 else "")
                         + ("1" if r and r[0] == 1.0 else "0") for r in rows)
            print(n, round(f, 3), ok, [round(r[1], 2) if r[0] == 1.0 else None for r in rows],
                  [round(v, 3) for v in p], file=log, flush=True)
            if f < fb:
                fb = f
                json.dump({"p": p, "f": f, "rows": rows}, open(best_path, "w"))
                print(n, "BEST", round(f, 3), file=log, flush=True)
        es.tell(xs, fs)
    p = json.load(open(best_path))["p"]
    with open(os.path.join(a.work, "motions", name), "w") as fh:
        fh.write(head + emit(apply(base, space, p, a.override_type)))
    print("final", fb, file=log, flush=True)


if __name__ == "__main__":
    main()
