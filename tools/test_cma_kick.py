#!/usr/bin/env python3
"""Tests of tools/cma_kick.py's data folders (session 8):
python3 -m unittest discover -s tools -p 'test_*.py'"""
import argparse
import json
import os
import statistics
import tempfile
import tomllib
import unittest

import cma_kick
import kick_long_gen as gen

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def searched_params(robot_type, ball, kick_toml=None):
    """params/kick.toml of a whole-genome search's data folder for
    `robot_type`, the type-0 step-in's motion genes and `ball` (from
    `kick_toml`, the text of a params file; None: the worktree's)."""
    n = len(gen.KINDS["stepin"][0])
    with open(f"{ROOT}/tools/kick_long_stepin_type0.json") as fh:
        x = json.load(fh)[:n] + ball
    with tempfile.TemporaryDirectory() as folder:
        cma_kick.make_data(ROOT, folder, x, None, robot_type, kick_toml, "stepin")
        with open(f"{folder}/params/kick.toml", "rb") as fh:
            return tomllib.load(fh)


class BallGenes(unittest.TestCase):
    BALL = [0.17, -0.01, 5.5]

    def test_a_type_block_that_sets_the_ball_place_gets_the_searched_values(self):
        # type 3's [type.3] sets all three ball fields, type 0's too
        for t in (0, 3):
            p = searched_params(t, self.BALL)
            block = p["type"][str(t)]
            for name, v in zip(cma_kick.BALL, self.BALL):
                self.assertAlmostEqual(block[name], v, places=4, msg=f"type {t} {name}")

    def test_a_type_block_keeps_only_the_fields_it_had(self):
        # a [type.1] that sets only its kick angle (as type 1's did before
        # session 8 gave it its own place): the place stays the default's
        with open(f"{ROOT}/params/kick.toml") as fh:
            text = fh.read()
        text = text[:text.index("\n[type.")] + "\n[type.1]\nlong_kick_angle_deg = 8.4\nsettle_time = 0.8\n"
        p = searched_params(1, self.BALL, text)
        block = p["type"]["1"]
        self.assertAlmostEqual(block["settle_time"], 0.8)
        self.assertAlmostEqual(block["long_kick_angle_deg"], self.BALL[2], places=4)
        self.assertNotIn("long_dist_to_ball", block)
        self.assertAlmostEqual(p["default"]["long_dist_to_ball"], self.BALL[0], places=4)

    def test_type_block_names_skips_comments_and_other_blocks(self):
        text = "[default]\na = 1\n[type.2]\n# b = 2\nc = 3\n[type.3]\nd = 4\n"
        self.assertEqual(cma_kick.type_block_names(text, 2), {"c"})
        self.assertEqual(cma_kick.type_block_names(text, 4), set())


class SeveralKicks(unittest.TestCase):
    @staticmethod
    def report(rows):
        return {"columns": ["travel_m", "dir_err_deg"], "rows": [{"values": v} for v in rows],
                "settings": {}}

    def test_kicks_of_splits_a_comma_list(self):
        self.assertEqual(cma_kick.kicks_of("long"), ["long"])
        self.assertEqual(cma_kick.kicks_of("long, long@90,"), ["long", "long@90"])

    def test_merged_report_scores_the_rows_of_every_kick(self):
        # straight: 7 m and 8 m, 2 and 4 deg; 90 deg: 1 m (a fall), 6 m, -10 deg and a
        # short kick without a direction (the bench writes null)
        a = self.report([[7.0, 2.0, None, 4.8, 0.0, 0.3, 5.0, 7.0, 4.0],
                         [8.0, -4.0, None, 4.8, 0.0, 0.3, 5.0, 7.5, 4.2]])
        b = self.report([[1.0, -10.0, None, 9.0, 1.0, 0.1, 2.0, 2.0, 3.0],
                         [6.0, None, None, 9.0, 0.0, 0.3, 5.0, 6.0, 4.0]])
        m = cma_kick.merged_report([a, b])
        self.assertEqual(len(m["rows"]), 4)
        self.assertAlmostEqual(m["settings"]["median_abs_dir_err_deg"], 4.0)
        f, mean, falls, _ = cma_kick.score(m, 4, height_gain=0.0, fall_penalty=20.0, dir_weight=0.1)
        self.assertAlmostEqual(mean, 5.5)
        self.assertEqual(falls, 1.0)
        # one fall in 4 kicks: 20 / 4; 4 deg at 0.1 a deg
        self.assertAlmostEqual(f, 5.5 - 5.0 - 0.4)
        self.assertIsNone(cma_kick.merged_report([self.report([[0.2, None]])])["settings"]
                          ["median_abs_dir_err_deg"])


class Speeds(unittest.TestCase):
    COLUMNS = ["travel_m", "dir_err_deg", "dist_err_m", "contact_s", "fell", "max_ball_z_m",
               "roll_s", "launch_mps", "foot_mps", "wall_s"]

    def test_the_medians_of_the_launch_and_foot_columns(self):
        rows = [dict(values=[8.0, 1.0, None, 4.0, 0.0, 0.3, 5.0, l, f, 2.0])
                for l, f in ((7.9, 3.8), (8.1, 4.1), (6.0, 4.6))]
        s = cma_kick.speeds(dict(columns=self.COLUMNS, rows=rows))
        self.assertAlmostEqual(s["launch_mps"], 7.9)
        self.assertAlmostEqual(s["foot_mps"], 4.1)
        # a report from before the elevation column
        self.assertIsNone(s["launch_elevation_deg"])
        cols = self.COLUMNS[:9] + ["launch_elevation_deg", "wall_s"]
        rows = [dict(values=[8.0, 1.0, None, 4.0, 0.0, 0.3, 5.0, 8.0, 4.0, e, 2.0])
                for e in (12.0, 30.0, 25.0)]
        self.assertAlmostEqual(cma_kick.speeds(dict(columns=cols, rows=rows))["launch_elevation_deg"],
                               25.0)

    def test_a_report_without_the_columns_or_rows_gives_none(self):
        none = dict(launch_mps=None, foot_mps=None, launch_elevation_deg=None)
        self.assertEqual(cma_kick.speeds(dict(columns=["travel_m"], rows=[dict(values=[8.0])])),
                         none)
        self.assertEqual(cma_kick.speeds(dict(columns=self.COLUMNS, rows=[])), none)


class BallJitter(unittest.TestCase):
    """--ball-jitter: each genome scored at its ball distance and J either
    side; --spread-weight: the travel's spread costs score (session 10)."""

    def test_offsets_and_only_the_distance_gene_moves(self):
        self.assertEqual(cma_kick.jitter_offsets(0.0), [0.0])
        self.assertEqual(cma_kick.jitter_offsets(0.004), [-0.004, 0.0, 0.004])
        n = len(gen.KINDS["stepin"][0])
        x = list(range(n)) + [0.17, -0.01, 9.5]
        y = cma_kick.with_ball_offset(x, "stepin", -0.004)
        self.assertAlmostEqual(y[n], 0.166)
        self.assertEqual(y[:n] + y[n + 1:], x[:n] + x[n + 1:])
        self.assertEqual(x[n], 0.17)

    def test_gene_stds_scales_the_named_genes_only(self):
        self.assertEqual(cma_kick.gene_stds("long_dist_to_ball:0.2", ["st_hip", "long_dist_to_ball"]),
                         [1.0, 0.2])
        self.assertEqual(cma_kick.gene_stds(None, ["st_hip"]), [1.0])
        with self.assertRaises(ValueError):
            cma_kick.gene_stds("st_knee:0.5", ["st_hip"])

    def test_run_benches_each_offset_with_its_own_ball_place(self):
        # a stand-in nao3d: one kick whose travel is the data folder's
        # [type.1] long_dist_to_ball, so the merged report shows which
        # places were benched
        with tempfile.TemporaryDirectory() as tmp:
            fake = f"{tmp}/nao3d"
            with open(fake, "w") as fh:
                fh.write("#!/usr/bin/env python3\n"
                         "import json, sys, tomllib\n"
                         "d = sys.argv[sys.argv.index('--data') + 1]\n"
                         "p = tomllib.load(open(d + '/params/kick.toml', 'rb'))\n"
                         "v = p['type']['1']['long_dist_to_ball']\n"
                         "print(json.dumps({'columns': ['travel_m', 'dir_err_deg'], "
                         "'rows': [{'values': [v, 1.0, None, 4.4, 0.0, 0.0]}], 'settings': {}}))\n")
            os.chmod(fake, 0o755)
            n = len(gen.KINDS["stepin"][0])
            with open(f"{ROOT}/tools/kick_long_stepin_type1.json") as fh:
                x = json.load(fh)[:n] + [0.17, -0.01, 9.5]
            with open(f"{ROOT}/params/kick.toml") as fh:
                text = fh.read()
            args = argparse.Namespace(root=ROOT, type=1, kick_toml=text, kind="stepin", kick="long",
                                      trials=1, servers=1, param_specs=[], ball_jitter=0.004)
            out = json.loads(cma_kick.run(fake, args, f"{tmp}/data", x, None))
            travel = sorted(r["values"][0] for r in out["rows"])
            for got, want in zip(travel, [0.166, 0.17, 0.174]):
                self.assertAlmostEqual(got, want, places=4)
            self.assertEqual(len(travel), 3)
            # the spread of those three travels costs score at the weight
            # asked, and nothing without one
            sd = statistics.pstdev(travel)
            f0 = cma_kick.score(out, 3, height_gain=0.0, dir_weight=0.0)[0]
            f1 = cma_kick.score(out, 3, height_gain=0.0, dir_weight=0.0, spread_weight=2.0)[0]
            self.assertAlmostEqual(f0, 0.17, places=4)
            self.assertAlmostEqual(f0 - f1, 2.0 * sd)
            self.assertGreater(sd, 0.003)


class Loft(unittest.TestCase):
    COLUMNS = ["travel_m", "dir_err_deg", "dist_err_m", "contact_s", "fell", "max_ball_z_m",
               "roll_s", "launch_mps", "foot_mps", "launch_elevation_deg", "wall_s"]

    def report(self, elevations):
        rows = [dict(values=[9.0, 0.0, None, 4.0, 0.0, 0.3, 5.0, 9.0, 4.0, e, 2.0])
                for e in elevations]
        return dict(columns=self.COLUMNS, rows=rows, settings=dict(median_abs_dir_err_deg=0.0))

    def test_the_loft_term_pulls_the_median_elevation_to_its_target(self):
        flat = self.report([8.0, 9.0, 10.0])
        lofted = self.report([26.0, 27.0, 40.0])
        kw = dict(height_gain=0.0, dir_weight=0.0, loft_weight=0.1, loft_target=28.0)
        self.assertAlmostEqual(cma_kick.score(flat, 3, **kw)[0], 9.0 - 0.1 * 19.0)
        self.assertAlmostEqual(cma_kick.score(lofted, 3, **kw)[0], 9.0 - 0.1 * 1.0)
        # no weight, no term; a report without the column scores as before
        self.assertAlmostEqual(cma_kick.score(flat, 3, height_gain=0.0, dir_weight=0.0)[0], 9.0)
        old = dict(flat, columns=self.COLUMNS[:9] + ["wall_s"])
        self.assertAlmostEqual(cma_kick.score(old, 3, **kw)[0], 9.0)


class FreeIndices(unittest.TestCase):
    NAMES = ["a", "b", "c", "run_up_time"]

    def test_without_free_every_gene_is_searched(self):
        self.assertEqual(cma_kick.free_indices(self.NAMES, None, ["run_up_time"]), [0, 1, 2, 3])

    def test_param_genes_are_searched_with_free(self):
        self.assertEqual(cma_kick.free_indices(self.NAMES, "c,a", ["run_up_time"]), [2, 0, 3])

    def test_a_param_gene_named_in_free_is_not_doubled(self):
        self.assertEqual(cma_kick.free_indices(self.NAMES, "run_up_time,b", ["run_up_time"]), [3, 1])

    def test_an_unknown_name_says_which(self):
        with self.assertRaises(SystemExit) as e:
            cma_kick.free_indices(self.NAMES, "a,nope", [])
        self.assertIn("nope", str(e.exception))


if __name__ == "__main__":
    unittest.main()
