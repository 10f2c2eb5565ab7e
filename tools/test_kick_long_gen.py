#!/usr/bin/env python3
"""Tests of tools/kick_long_gen.py's catch kind (session 7):
python3 -m unittest discover -s tools -p 'test_*.py'"""
import random
import unittest

import kick_long_gen as gen


def random_genome(r, lo, hi):
    return [r.uniform(a, b) for a, b in zip(lo, hi)]


class CatchKind(unittest.TestCase):
    def test_catch_is_the_thrust_motion_with_a_catch_frame_after_the_strike(self):
        r = random.Random(7)
        n = len(gen.NAMES_THRUST)
        for _ in range(200):
            thrust = random_genome(r, gen.LO_THRUST, gen.HI_THRUST)
            catch = gen.catch_of_thrust(thrust)
            frames = gen.frames_of_catch(catch)
            names = [f[0] for f in frames]
            i = names.index("strike")
            self.assertEqual(names[i + 1], "catch")
            without = frames[:i + 1] + frames[i + 2:]
            self.assertEqual(without, gen.frames_of_thrust(thrust))
            self.assertEqual(catch[:n], thrust)

    def test_catch_of_thrust_keeps_the_ball_genes_after_the_motion(self):
        thrust = list(gen.X0_THRUST) + [0.1, -0.02, 8.0]
        catch = gen.catch_of_thrust(thrust)
        self.assertEqual(len(catch), len(gen.NAMES_CATCH) + 3)
        self.assertEqual(catch[-3:], [0.1, -0.02, 8.0])
        self.assertEqual(catch[len(gen.NAMES_THRUST):len(gen.NAMES_CATCH)],
                         gen.X0_CATCH[len(gen.NAMES_THRUST):])

    def test_catch_frame_keeps_the_kicking_foot_level_and_the_support_lean(self):
        r = random.Random(3)
        for _ in range(200):
            x = random_genome(r, gen.LO_CATCH, gen.HI_CATCH)
            p = dict(zip(gen.NAMES_CATCH, x))
            name, d, sat, j = gen.catch_frame(p, p["shift_roll"])
            self.assertEqual((name, d, sat), ("catch", p["c_dur"], True))
            self.assertEqual(j["left_ankle_roll"], -j["left_hip_roll"])
            self.assertEqual(j["right_ankle_roll"], -j["right_hip_roll"])
            lean = j["right_hip_pitch"] + j["right_knee_pitch"] + j["right_ankle_pitch"]
            if -45 < j["right_ankle_pitch"] < 70:
                self.assertAlmostEqual(lean, p["c_lean"])

    def test_longer_returns_than_the_thrust_bounds_are_played(self):
        x = list(gen.X0_CATCH)
        x[gen.NAMES_CATCH.index("recover_dur")] = 1.8
        x[gen.NAMES_CATCH.index("back_dur")] = 1.5
        d = {f[0]: f[1] for f in gen.frames_of_catch(x)}
        self.assertEqual((d["recover"], d["shift_back"]), (1.8, 1.5))
        # out of the catch bounds: clipped
        x[gen.NAMES_CATCH.index("recover_dur")] = 9.0
        d = {f[0]: f[1] for f in gen.frames_of_catch(x)}
        self.assertEqual(d["recover"], 2.0)

    def test_recover_weight_goes_from_the_stand_to_the_support_foot(self):
        x = list(gen.X0_CATCH)
        i = gen.NAMES_CATCH.index("rec_w")
        rec = lambda: next(f[3] for f in gen.frames_of_catch(x) if f[0] == "recover")
        x[i] = 0.0
        j = rec()
        self.assertEqual((j["left_hip_roll"], j["right_hip_roll"]),
                         (-gen.STAND["roll"], gen.STAND["roll"]))
        x[i] = 1.0
        j = rec()
        r = x[gen.NAMES_CATCH.index("shift_roll")]
        self.assertEqual((j["left_hip_roll"], j["right_hip_roll"]), (r - 7.0, r))
        x[i] = 0.5
        j = rec()
        self.assertAlmostEqual(j["right_hip_roll"], (r + gen.STAND["roll"]) / 2)
        self.assertEqual(j["right_ankle_roll"], -j["right_hip_roll"])

    def test_toml_writes_the_catch_frame_and_type_overrides(self):
        r = random.Random(5)
        x = random_genome(r, gen.LO_CATCH, gen.HI_CATCH)
        y = random_genome(r, gen.LO_CATCH, gen.HI_CATCH)
        text = gen.toml(x, None, {3: y}, kind="catch")
        self.assertIn('name = "catch"', text)
        self.assertIn("(--kind catch)", text)
        self.assertEqual(text.count("[[frame]]"), 7)
        self.assertIn("types = [3]", text)


class MixedKinds(unittest.TestCase):
    def test_a_catch_type_in_a_chamber_file_leaves_the_other_types_motion_alone(self):
        r = random.Random(11)
        for _ in range(50):
            chamber = random_genome(r, gen.LO, gen.HI)
            catch = random_genome(r, gen.LO_CATCH, gen.HI_CATCH)
            held = gen.with_catch_hold(gen.frames_of(chamber))
            plain = gen.frames_of(chamber)
            self.assertEqual(len(held), len(plain) + 1)
            # the same holds, the same total time
            self.assertAlmostEqual(sum(f[1] for f in held), sum(f[1] for f in plain))
            self.assertEqual([f[3] for f in held if f[0] != "catch"], [f[3] for f in plain])
            self.assertEqual(next(f[3] for f in held if f[0] == "catch"), {})
            text = gen.toml(chamber, None, {0: ("catch", catch)}, kind="chamber")
            self.assertEqual(text.count("[[frame]]"), 7)
            self.assertEqual(text.count("types = [0]"), 7)

    def test_an_override_that_leaves_a_default_joint_is_refused(self):
        # a chamber type in a catch file: its frames do not name the catch
        # kind's support hip yaw-pitch and shoulder rolls
        with self.assertRaises(ValueError):
            gen.toml(gen.X0_CATCH, None, {2: ("chamber", gen.X0)}, kind="catch")

    def test_same_kind_files_are_written_as_before(self):
        x = list(gen.X0)
        y = list(gen.X0)
        y[0] += 1.0
        self.assertEqual(gen.toml(x, None, {1: y}), gen.toml(x, None, {1: ("chamber", y)}))
        self.assertNotIn('name = "catch"', gen.toml(x, None, {1: y}))


if __name__ == "__main__":
    unittest.main()
