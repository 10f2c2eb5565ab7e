#!/usr/bin/env python3
"""Writes motions/kick_long.toml from a parameter vector (CMA-ES genome).
Dev tool for the long keyframe kick (issue 7); only writes a data file."""
import json, sys

NAMES = ["shift_roll", "shift_dur", "wind_hip", "wind_knee", "wind_ankle", "wind_dur",
         "support_hip", "strike_hip", "strike_knee", "strike_ankle", "strike_dur",
         "follow_dur", "support_knee", "lean_roll", "arm", "recover_dur", "lift_dur"]
X0 = [13.0, 0.30, -10.0, -110.0, 20.0, 0.25,
      30.0, 70.0, -10.0, -10.0, 0.10,
      0.15, 40.0, 0.0, 40.0, 0.35, 0.2]
LO = [6, 0.15, -25, -130, -40, 0.1, 5, 20, -60, -45, 0.04, 0.04, -90, -6, 0, 0.2, 0.08]
HI = [20, 0.8, 30, -50, 60, 0.5, 60, 100, 0, 50, 0.3, 0.4, -10, 6, 90, 0.8, 0.5]

def clip(x):
    return [min(max(v, lo), hi) for v, lo, hi in zip(x, LO, HI)]

def frames_of(x):
    """The motion's frames (name, duration, saturate, joints) for genome x."""
    p = dict(zip(NAMES, clip(x)))
    r = p["shift_roll"]; k = r - 7.0
    # stance of the walk's stand (type 0): hip 25, knee -65, ankle 40
    st = dict(hip=25.2, knee=-65.4, ankle=40.2)
    f = lambda d: "{ " + ", ".join(f"{a} = {b:.2f}" for a, b in d.items()) + " }"
    frames = []
    sh, sk = p["support_hip"], p["support_knee"]
    sa = -(sh + sk)
    # double support: weight over the right foot, both legs to the support
    # leg's angles (slow, or the stretch throws the body up)
    frames.append(("shift", p["shift_dur"], True, dict(
        left_hip_roll=k, right_hip_roll=r, left_ankle_roll=-k, right_ankle_roll=-r,
        hip_pitch=sh, knee_pitch=sk, ankle_pitch=sa, hip_yaw_pitch=0)))
    frames.append(("lift", p["lift_dur"], True, dict(
        left_hip_pitch=sh + 20, left_knee_pitch=sk - 50, left_ankle_pitch=sa + 30,
        right_hip_roll=r + p["lean_roll"], right_ankle_roll=-r - p["lean_roll"])))
    frames.append(("wind_up", p["wind_dur"], True, dict(
        left_hip_pitch=p["wind_hip"], left_knee_pitch=p["wind_knee"], left_ankle_pitch=p["wind_ankle"],
        right_shoulder_pitch=-90 + p["arm"], left_shoulder_pitch=-90 - p["arm"] * 0.5)))
    frames.append(("strike", p["strike_dur"], True, dict(
        left_hip_pitch=p["strike_hip"], left_knee_pitch=p["strike_knee"], left_ankle_pitch=p["strike_ankle"],
        right_shoulder_pitch=-90 - p["arm"] * 0.5, left_shoulder_pitch=-90 + p["arm"])))
    frames.append(("follow", p["follow_dur"], True, dict()))
    frames.append(("recover", p["recover_dur"], True, dict(
        left_hip_pitch=sh, left_knee_pitch=sk, left_ankle_pitch=sa,
        right_hip_roll=r, right_ankle_roll=-r, shoulder_pitch=-90)))
    frames.append(("shift_back", 0.4, True, dict(
        left_hip_roll=-3.6, right_hip_roll=3.7, left_ankle_roll=3.6, right_ankle_roll=-3.7,
        hip_pitch=st["hip"], knee_pitch=st["knee"], ankle_pitch=st["ankle"])))
    return frames


def toml(x, header="", overrides=None):
    """The motion file for genome x, with per-type genomes as overrides."""
    f = lambda d: "{ " + ", ".join(f"{a} = {b:.2f}" for a, b in d.items()) + " }"
    frames = frames_of(x)
    per_type = {t: frames_of(xt) for t, xt in (overrides or {}).items()}
    out = [header.rstrip("\n"), 'name = "kick_long"',
           'description = "long keyframe kick with the left foot (mirrored for the right)"',
           'interpolation = "smooth"', ""]
    out.append("[[abort]]\nwhen = \"tilt_above\"\nvalue = 45.0\n")
    for i, (name, d, sat, j) in enumerate(frames):
        out.append(f"[[frame]]\nname = \"{name}\"\nduration = {d:.3f}")
        if sat: out.append("saturate = true")
        out.append(f"joints = {f(j)}\n")
        for t, fr in sorted(per_type.items()):
            _, dt, _, jt = fr[i]
            diff = {k: v for k, v in jt.items() if abs(v - j.get(k, 1e9)) > 1e-6}
            if abs(dt - d) < 1e-6 and not diff:
                continue
            out.append(f"  [[frame.override]]\n  types = [{t}]\n  duration = {dt:.3f}")
            out.append(f"  joints = {f(diff)}\n")
    return "\n".join(out)

if __name__ == "__main__":
    x = json.loads(sys.argv[1]) if len(sys.argv) > 1 else X0
    sys.stdout.write(toml(x))
