#!/usr/bin/env python3
"""Tests of tools/kick_long_gen.py's run-up kind (session 8, lead R):
python3 -m unittest discover -s tools -p 'test_*.py'"""
import math
import os
import random
import re
import tempfile
import unittest

import kick_long_gen as gen
from test_kick_long_gen import keeps_ball_genes, random_genome


def sole(j, side, lean):
    """The sole's place (x ahead of the hip, h under it, m) that a frame's
    hip and knee pitch of `side` give with the torso leaning `lean` deg
    (the forward kinematics of gen.leg_angles' two-link leg)."""
    t = math.radians(j[side + "_hip_pitch"] - lean)
    q = math.radians(j[side + "_knee_pitch"])
    return (gen.THIGH * math.sin(t) + gen.SHIN * math.sin(t + q),
            gen.THIGH * math.cos(t) + gen.SHIN * math.cos(t + q))


def in_reach(x, h):
    return math.hypot(x, h) < gen.THIGH + gen.SHIN - 1e-4


class RunupKind(unittest.TestCase):
    def test_runup_is_the_stepin_motion_begun_with_step_and_land(self):
        r = random.Random(23)
        n = len(gen.NAMES_STEPIN)
        for _ in range(200):
            stepin = random_genome(r, gen.LO_STEPIN, gen.HI_STEPIN)
            runup = gen.runup_of_stepin(stepin)
            self.assertEqual(runup[:n], stepin)
            frames = gen.frames_of_runup(runup)
            self.assertEqual([f[0] for f in frames[:4]], ["step", "land", "lift", "plant"])
            self.assertEqual(frames[2:], gen.frames_of_stepin(stepin))

    def test_runup_of_stepin_keeps_the_ball_genes_after_the_motion(self):
        keeps_ball_genes(self, gen.runup_of_stepin, gen.X0_STEPIN, gen.NAMES_RUNUP,
                         gen.X0_RUNUP, [0.45, -0.02, 7.0])

    def test_step_lifts_the_kicking_foot_ahead_with_the_weight_on_the_support_foot(self):
        r = random.Random(29)
        checked = 0
        for _ in range(300):
            x = random_genome(r, gen.LO_RUNUP, gen.HI_RUNUP)
            p = dict(zip(gen.NAMES_RUNUP, x))
            (name, d, _, j), land = gen.runup_frames(p)
            self.assertEqual((name, d), ("step", p["s_dur"]))
            # the shift's rolls: the weight over the right (support) foot
            self.assertEqual(j["right_hip_roll"], p["s_roll"])
            self.assertEqual(j["left_hip_roll"], p["s_roll"] - 7.0)
            self.assertEqual(j["left_ankle_roll"], -j["left_hip_roll"])
            self.assertEqual(j["right_ankle_roll"], -j["right_hip_roll"])
            left, right = (p["s_fx"], p["s_h"] - p["s_lift"]), (p["s_bx"], p["s_h"])
            if not (in_reach(*left) and in_reach(*right)):
                continue
            for side, want in (("left", left), ("right", right)):
                got = sole(j, side, p["s_lean"])
                self.assertAlmostEqual(got[0], want[0])
                self.assertAlmostEqual(got[1], want[1])
                a = j[side + "_ankle_pitch"]
                if -45 < a < 70:  # the sole level (the ankle in its range)
                    self.assertAlmostEqual(j[side + "_hip_pitch"] + j[side + "_knee_pitch"] + a,
                                           p["s_lean"])
            checked += 1
        self.assertGreater(checked, 100)

    def test_land_puts_both_soles_down_and_rolls_the_weight_toward_the_kicking_foot(self):
        r = random.Random(31)
        for _ in range(300):
            x = random_genome(r, gen.LO_RUNUP, gen.HI_RUNUP)
            p = dict(zip(gen.NAMES_RUNUP, x))
            _, (name, d, _, j) = gen.runup_frames(p)
            self.assertEqual((name, d), ("land", p["d_dur"]))
            # the lift's (mirrored shift's) rolls, d_roll of them
            self.assertEqual(j["left_hip_roll"], -p["d_roll"])
            self.assertEqual(j["right_hip_roll"], 7.0 - p["d_roll"])
            self.assertEqual(j["left_ankle_roll"], p["d_roll"])
            for side, fx in (("left", p["d_fx"]), ("right", p["d_bx"])):
                if in_reach(fx, p["s_h"]):
                    got = sole(j, side, p["d_lean"])
                    self.assertAlmostEqual(got[0], fx)
                    self.assertAlmostEqual(got[1], p["s_h"])

    def test_out_of_bounds_runup_genes_are_clipped(self):
        x = list(gen.X0_RUNUP)
        x[gen.NAMES_RUNUP.index("s_dur")] = 9.0
        x[gen.NAMES_RUNUP.index("d_fx")] = 4.0
        frames = gen.frames_of_runup(x)
        self.assertEqual(frames[0][1], gen.HI_RUNUP[gen.NAMES_RUNUP.index("s_dur")])
        p = dict(zip(gen.NAMES_RUNUP, gen.X0_RUNUP))
        want = gen.leg_angles(gen.HI_RUNUP[gen.NAMES_RUNUP.index("d_fx")], p["s_h"], p["d_lean"])
        self.assertAlmostEqual(frames[1][3]["left_hip_pitch"], want[0])

    def test_toml_writes_the_runup_frames_first(self):
        r = random.Random(37)
        x = random_genome(r, gen.LO_RUNUP, gen.HI_RUNUP)
        text = gen.toml(x, kind="runup")
        self.assertIn("(--kind runup)", text)
        self.assertIn("# The run-up kick", text)
        self.assertEqual(text.count("[[frame]]"), 10)
        names = re.findall(r'(?m)^name = "(\w+)"$', text)
        self.assertEqual(names[1:5], ["step", "land", "lift", "plant"])


class WalkinKind(unittest.TestCase):
    def test_walkin_is_the_catch_motion_without_its_shift(self):
        r = random.Random(41)
        for _ in range(200):
            x = random_genome(r, gen.LO_CATCH, gen.HI_CATCH)
            frames = gen.frames_of_walkin(x)
            self.assertEqual(frames, gen.frames_of_catch(x)[1:])
            self.assertEqual(frames[0][0], "windup")
        text = gen.toml(gen.X0_CATCH, kind="walkin")
        self.assertIn("(--kind walkin)", text)
        self.assertNotIn('name = "shift"', text)
        self.assertEqual(text.count("[[frame]]"), 6)


class ParamGenes(unittest.TestCase):
    def test_param_genes_parse_and_go_clipped_into_the_type_block(self):
        import cma_kick
        specs = cma_kick.parse_param_genes("run_up_time:0.2:1.6:0.6,run_up_speed:0.1:0.9:0.5")
        self.assertEqual(specs, [("run_up_time", 0.2, 1.6, 0.6), ("run_up_speed", 0.1, 0.9, 0.5)])
        self.assertEqual(cma_kick.parse_param_genes(None), [])
        root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        with tempfile.TemporaryDirectory() as d:
            cma_kick.make_data(root, d, list(gen.X0_CATCH) + [0.5, 0.0, 5.0], kind="walkin")
            cma_kick.write_param_genes(d, 0, specs, [0.9, 3.0])
            text = open(f"{d}/params/kick.toml").read()
            block = text[re.search(r"(?m)^\[type\.0\]", text).end():]
            block = block[:re.search(r"(?m)^\[type\.1\]", block).start()]
            self.assertIn("run_up_time = 0.9000", block)
            self.assertIn("run_up_speed = 0.9000", block)  # clipped to its bound
            # the walk-in stands as far back as the run-up may
            v = float(re.search(r"(?m)^long_dist_to_ball = (.*)$", block).group(1))
            self.assertAlmostEqual(v, 0.5)
            # the other types keep the default (off)
            rest = text[re.search(r"(?m)^\[type\.1\]", text).start():]
            self.assertNotIn("run_up_time", rest)


class RunupBallPlace(unittest.TestCase):
    def test_the_runup_stands_farther_back_than_the_stepin_may(self):
        import cma_kick
        root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        for kind, x0, want in (("runup", gen.X0_RUNUP, 0.55), ("stepin", gen.X0_STEPIN, 0.40),
                                 ("walkin", gen.X0_CATCH, 0.55)):
            with tempfile.TemporaryDirectory() as d:
                cma_kick.make_data(root, d, list(x0) + [0.55, 0.0, 5.0], kind=kind)
                text = open(f"{d}/params/kick.toml").read()
                # type 0's block sets the ball place: the searched value goes there
                block = text[re.search(r"(?m)^\[type\.0\]", text).end():]
                v = float(re.search(r"(?m)^long_dist_to_ball = (.*)$", block).group(1))
                self.assertAlmostEqual(v, want)
                motion = open(f"{d}/motions/kick_long.toml").read()
                self.assertEqual('name = "step"' in motion, kind == "runup")
                self.assertEqual('name = "lift"' in motion, kind != "walkin")


if __name__ == "__main__":
    unittest.main()
