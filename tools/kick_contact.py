#!/usr/bin/env python3
"""Where a kick's toe meets the ball, from the server's own positions
(dev tool for issue 7).

    RUST_LOG=nao3d::trainer::kick_bench=debug nao3d bench kick --type T \\
        --kick long --trials N --monitor-step 0.02 2> trace.txt
    tools/kick_contact.py trace.txt

With a 0.02 s monitor step the kick bench's debug trace has the ball and
every toe edge once a physics step. For each kick (each time the resting
ball starts to move) this prints one line: the contact state (the last
state before the ball moved: the server found the overlap there and
resolved it in the next step), the kicking toe there relative to the
ball's centre (m: along the ball's launch heading, across it, up), the
toe's velocity over the step into that state (what the server's bounce
sees) and over the step after it, the launch (m/s, elevation deg), and
launch / (toe velocity . launch direction): about 1.8-1.9 for the NAO's
foot (the ball's bounce 0.8, the foot many times the ball's mass); and
the support foot's toe edge height (0.009 m flat: more, the support foot
has rolled back onto its heel and the whole body with it); and the
kicking foot's pitch at the contact state (deg, toe down -: from its
origin to its toe edge, scene::TOE_EDGE, roll taken as 0) with the ball's
centre in that foot's own sagittal frame (m from the toe edge: along the
sole, f, and up from it, u; the foot box is 0.02 m high, so u over 0.02
with f near 0 is the box's top front edge or its instep, f over 0 its
front face).
"""
import math
import re
import sys

STEP = 0.02
MOVED = 1e-4  # m: the ball has moved
KICKED = 1.0  # m/s: a kick, not the ball settling (the kick bench's KICK_SPEED)
# scene::TOE_EDGE: the toe edge in the foot's body frame (m; x right, y
# forward, z up), 0.08 ahead of the foot's origin and 0.01 under it
TOE_FORWARD, TOE_DOWN = 0.08, 0.01


def vec(text, name):
    m = re.search(name + r"=\[([^\[\]]*)\]", text)
    return [float(x) for x in m.group(1).split(",")] if m else None


def rows(lines):
    """(time, ball, [toe, ...], [foot, ...]) for each kick bench trace
    line (the feet's origins in the toes' order; [] in a trace without them)."""
    out = []
    for line in lines:
        if "kick bench" not in line or "toes=" not in line:
            continue
        t = re.search(r"time=([-\d.e]+)", line)
        ball = vec(line, "ball")
        toes = re.search(r"toes=\[(.*)\]", line)
        if not (t and ball and toes):
            continue
        pts = [[float(x) for x in g.split(",")] for g in re.findall(r"\[([^\[\]]*)\]", toes.group(1))]
        feet = [[float(x) for x in g.split(",")]
                for g in re.findall(r"\((?:true|false), \[([^\[\]]*)\]\)", line)]
        out.append((float(t.group(1)), ball, pts, feet if len(feet) == len(pts) else []))
    return out


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def norm(a):
    return math.sqrt(dot(a, a))


def contacts(samples):
    """One dict per kick: the ball at rest, then moving."""
    found = []
    for i in range(2, len(samples) - 1):
        t, ball, toes, feet = samples[i]
        tn, ball_n, toes_n, _ = samples[i + 1]
        tp, ball_p, toes_p, _ = samples[i - 1]
        if norm(sub(ball, ball_p)) > MOVED or norm(sub(ball_n, ball)) <= MOVED:
            continue
        if not (abs(tn - t - STEP) < 1e-3 and abs(t - tp - STEP) < 1e-3):
            continue  # not a 0.02 s trace here
        if not toes or len(toes) != len(toes_p) or len(toes) != len(toes_n):
            continue
        # the kicking toe: the one nearest the ball at the contact state
        k = min(range(len(toes)), key=lambda j: norm(sub(toes[j], ball)))
        launch = [x / STEP for x in sub(ball_n, ball)]
        speed = norm(launch)
        if speed < KICKED:
            continue
        u = [x / speed for x in launch]
        heading = math.atan2(u[1], u[0])
        along = [math.cos(heading), math.sin(heading), 0.0]
        across = [-math.sin(heading), math.cos(heading), 0.0]
        rel = sub(toes[k], ball)
        v_in = [x / STEP for x in sub(toes[k], toes_p[k])]
        v_out = [x / STEP for x in sub(toes_n[k], toes[k])]
        frame = lambda v: [dot(v, along), dot(v, across), v[2]]
        normal_in = dot(v_in, u)
        # the other foot's toe edge over the grass (flat: 0.009 m; higher:
        # the support foot has rolled onto its heel)
        others = [toes[j][2] for j in range(len(toes)) if j != k]
        pitch, foot_f, foot_u = foot_frame(feet[k], toes[k], ball) if feet else (float("nan"),) * 3
        found.append(
            dict(
                time=t,
                toe=frame(rel),
                v_in=frame(v_in),
                v_out=frame(v_out),
                launch=speed,
                elevation=math.degrees(math.asin(max(-1.0, min(1.0, u[2])))),
                ratio=speed / normal_in if normal_in > 1e-6 else float("nan"),
                normal_in=normal_in,
                normal_out=dot(v_out, u),
                support_toe_z=min(others) if others else float("nan"),
                foot_pitch=pitch,
                centre_f=foot_f,
                centre_u=foot_u,
            )
        )
    return found


def foot_frame(foot, toe, ball):
    """The foot's pitch (deg, toe down -) from its origin `foot` and its toe
    edge `toe` (roll taken as 0), and the ball's centre relative to the toe
    edge along the sole (f) and up from it (u), m."""
    d = sub(toe, foot)
    yaw = math.atan2(d[1], d[0])
    pitch = math.atan2(d[2], math.hypot(d[0], d[1])) + math.atan2(TOE_DOWN, TOE_FORWARD)
    c = sub(ball, toe)
    ahead = c[0] * math.cos(yaw) + c[1] * math.sin(yaw)
    f = ahead * math.cos(pitch) + c[2] * math.sin(pitch)
    u = -ahead * math.sin(pitch) + c[2] * math.cos(pitch)
    return math.degrees(pitch), f, u


def line(c):
    f = lambda v: "(" + ", ".join(f"{x:+.3f}" for x in v) + ")"
    g = lambda v: "(" + ", ".join(f"{x:+.2f}" for x in v) + ")"
    return (
        f"t {c['time']:.2f}: toe at {f(c['toe'])} m of the ball; toe velocity in {g(c['v_in'])}, "
        f"out {g(c['v_out'])} m/s; launch {c['launch']:.2f} m/s at {c['elevation']:.1f} deg; "
        f"along it: toe in {c['normal_in']:.2f}, out {c['normal_out']:.2f} m/s; ratio {c['ratio']:.2f}; "
        f"support toe {c['support_toe_z']:.3f} m up; foot pitch {c['foot_pitch']:+.0f} deg, "
        f"ball centre f {c['centre_f']:+.3f} u {c['centre_u']:+.3f} m of the toe edge"
    )


def main(argv):
    if len(argv) != 2:
        sys.exit(__doc__)
    with open(argv[1]) as f:
        found = contacts(rows(f))
    if not found:
        sys.exit("no contact found (a 0.02 s --monitor-step trace with nao3d::trainer::kick_bench=debug?)")
    for c in found:
        print(line(c))


if __name__ == "__main__":
    main(sys.argv)
