#!/usr/bin/env python3
"""Tests of tools/kick_contact.py: python3 -m unittest discover -s tools -p 'test_*.py'"""
import math
import unittest

import kick_contact as kc


def trace_line(t, ball, toes):
    toes_s = ", ".join("[" + ", ".join(f"{x}" for x in p) + "]" for p in toes)
    return (f"2026-12-14T12:00:00Z DEBUG nao3d::trainer::kick_bench: kick bench time={t:.5f} "
            f"torso=[-9.4, 0.0, 0.38] up=[0.0, 0.0] ball=[{ball[0]}, {ball[1]}, {ball[2]}] "
            f"feet=[(false, [-9.1, -0.07, 0.02]), (true, [-9.2, 0.05, 0.02])] toes=[{toes_s}]")


class Contact(unittest.TestCase):
    def kick(self, toe_v, launch_v, toe_at_contact):
        """A toe moving at toe_v (m/s) reaches toe_at_contact at t = 1.00,
        the ball (at rest at -9, 0, 0.042) leaves at launch_v."""
        ball0 = [-9.0, 0.0, 0.042]
        support = [-9.1, -0.1, 0.01]
        lines = []
        for i in range(-3, 4):
            t = 1.0 + 0.02 * i
            toe = [c + v * 0.02 * i for c, v in zip(toe_at_contact, toe_v)]
            ball = ball0 if i <= 0 else [b + v * 0.02 * i for b, v in zip(ball0, launch_v)]
            lines.append(trace_line(t, ball, [support, toe]))
        # a settling ball afterwards is no kick
        lines.append(trace_line(1.2, [-8.0, 0.0, 0.042], [support, toe]))
        lines.append(trace_line(1.22, [-8.0002, 0.0, 0.042], [support, toe]))
        return kc.contacts(kc.rows(lines))

    def test_the_contact_state_the_toe_and_the_ratio(self):
        up = math.radians(30)
        launch = [9.0 * math.cos(up), 0.0, 9.0 * math.sin(up)]
        found = self.kick([5.0, 0.0, 0.0], launch, [-9.02, 0.0, 0.02])
        self.assertEqual(len(found), 1)
        c = found[0]
        self.assertAlmostEqual(c["time"], 1.0, places=6)
        for got, want in zip(c["toe"], [-0.02, 0.0, -0.022]):
            self.assertAlmostEqual(got, want, places=6)
        self.assertAlmostEqual(c["launch"], 9.0, places=6)
        self.assertAlmostEqual(c["elevation"], 30.0, places=6)
        # the toe's 5 m/s along the ground, 30 deg off the launch
        self.assertAlmostEqual(c["normal_in"], 5.0 * math.cos(up), places=6)
        self.assertAlmostEqual(c["ratio"], 9.0 / (5.0 * math.cos(up)), places=6)
        self.assertAlmostEqual(c["support_toe_z"], 0.01, places=6)

    def test_the_launch_heading_frames_the_toe(self):
        # launched along +y: the toe's +y velocity is along it, its x across
        found = self.kick([1.0, 4.0, 0.0], [0.0, 8.0, 0.0], [-9.0, -0.03, 0.03])
        self.assertEqual(len(found), 1)
        c = found[0]
        for got, want in zip(c["v_in"], [4.0, -1.0, 0.0]):
            self.assertAlmostEqual(got, want, places=6)
        self.assertAlmostEqual(c["ratio"], 2.0, places=6)

    def test_the_foot_frame_of_a_pointed_foot(self):
        # a foot pitched 45 deg toe down, heading 90 deg (+y): its toe edge
        # 0.08 along the sole and 0.01 under it; the ball's centre 0.03 up
        # from the toe edge (normal to the sole) and 0.005 along it
        p = math.radians(-45)
        foot = [1.0, 2.0, 0.1]
        along = [0.0, math.cos(p), math.sin(p)]
        up = [0.0, -math.sin(p), math.cos(p)]
        toe = [f + 0.08 * a - 0.01 * u for f, a, u in zip(foot, along, up)]
        ball = [t + 0.005 * a + 0.03 * u for t, a, u in zip(toe, along, up)]
        pitch, f, u = kc.foot_frame(foot, toe, ball)
        self.assertAlmostEqual(pitch, -45.0, places=6)
        self.assertAlmostEqual(f, 0.005, places=9)
        self.assertAlmostEqual(u, 0.03, places=9)

    def test_the_feet_come_with_the_toes(self):
        found = self.kick([5.0, 0.0, 0.0], [8.0, 0.0, 0.0], [-9.02, 0.0, 0.02])
        # the helper's feet: the kicking (second) foot's origin at
        # (-9.2, 0.05, 0.02), its toe edge at (-9.02, 0, 0.02): not a rigid
        # foot, but its pitch is the one from those two points
        d = [-9.02 + 9.2, -0.05, 0.0]
        want = math.degrees(math.atan2(0.0, math.hypot(d[0], d[1])) + math.atan2(0.01, 0.08))
        self.assertAlmostEqual(found[0]["foot_pitch"], want, places=6)

    def test_a_coarse_trace_has_no_contact(self):
        lines = [trace_line(1.0 + 0.04 * i, [-9.0 + (0.3 * i if i > 0 else 0), 0, 0.042], [[0, 0, 0]])
                 for i in range(-2, 3)]
        self.assertEqual(kc.contacts(kc.rows(lines)), [])


if __name__ == "__main__":
    unittest.main()
