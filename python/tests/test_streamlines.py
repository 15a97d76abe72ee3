"""Streamlines through Python are those of `polyp-cad streamlines --csv` for the same input, to the last printed
digit; the per-line arrays are consistent; the candidate features follow the analytic truth of simple lines."""

import math
import os
import subprocess
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import loc_test_support as T  # noqa: E402

import linesofcurvature as loc  # noqa: E402


def csv_of(lines):
    """The CSV polyp-cad streamlines --csv writes (src/Core/itkStreamlineWriters.cxx), made from the Python arrays."""
    rows = ["line,family,closed,x,y,z,nx,ny,nz,k1,k2\n"]
    for s, line in enumerate(lines):
        for p, n, k1, k2 in zip(line["points"], line["normals"], line["k1"], line["k2"]):
            rows.append(
                "%d,%s,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.8g,%.8g\n"
                % (s, line["family"], 1 if line["closed"] else 0, p[0], p[1], p[2], n[0], n[1], n[2], k1, k2)
            )
    return "".join(rows)


class SameAsCommandLine(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cad = T.tool("LOC_POLYP_CAD")
        cls.dir = T.workdir("streamlines")
        cls.image = os.path.join(cls.dir, "torus.nrrd")
        # The input file is written from NumPy by the package (ITK's writer), then read by both.
        loc.write_volume(T.render_torus(), cls.image, origin=T.ORIGIN)

    def run_cli(self, name, *options):
        if self.cad is None:
            self.skipTest("LOC_POLYP_CAD not set")
        out = os.path.join(self.dir, name + ".csv")
        subprocess.run(
            [self.cad, "streamlines", "--image", self.image, "--csv", out] + list(options),
            check=True,
            stdout=subprocess.DEVNULL,
        )
        with open(out) as f:
            return f.read()

    def test_default_tracing(self):
        expected = self.run_cli("default", "--center", "28,0,0", "--sigma", "1", "--iso", "-500")
        lines = loc.streamlines(loc.read_volume(self.image), (28, 0, 0), sigma=1.0, iso=-500.0)
        self.assertGreater(len(lines), 10)
        self.assertEqual(set(line["family"] for line in lines), {"max", "min"})
        self.assertEqual(csv_of(lines), expected)
        # The NumPy array itself (never written) gives the same lines as the file.
        again = loc.streamlines(T.render_torus(), (28, 0, 0), sigma=1.0, iso=-500.0, origin=T.ORIGIN)
        self.assertEqual(csv_of(again), expected)
        print("\n%d streamlines, %d points: identical to polyp-cad streamlines --csv" % (len(lines), sum(len(l["points"]) for l in lines)))

    def test_other_options(self):
        expected = self.run_cli(
            "rk4", "--center", "28,0,0", "--sigma", "1", "--iso", "-500", "--family", "max", "--integrator", "rk4",
            "--interpolation", "cubic", "--spacing", "even:1.5", "--radius", "10",
        )
        lines = loc.streamlines(
            loc.read_volume(self.image), [28, 0, 0], radius=10, sigma=1.0, iso=-500.0, family="max",
            integrator="rk4", interpolation="cubic", seeding="even", even_spacing=1.5,
        )
        self.assertTrue(all(line["family"] == "max" for line in lines))
        self.assertEqual(csv_of(lines), expected)

    def test_line_arrays(self):
        lines = loc.streamlines(T.render_torus(), (28, 0, 0), radius=10, sigma=1.0, iso=-500.0, origin=T.ORIGIN)
        self.assertEqual(set(lines.summaries), {"max", "min"})
        for line in lines:
            n = len(line["points"])
            self.assertEqual(line["points"].shape, (n, 3))
            self.assertEqual(line["normals"].shape, (n, 3))
            self.assertEqual(line["k1"].shape, (n,))
            np.testing.assert_allclose(np.linalg.norm(line["normals"], axis=1), 1.0, atol=1e-9)
            # on the -500 HU surface (phi = 0), within the patch, k1 = 1/8 across the tube
            self.assertLess(float(np.max(np.abs(T.torus_phi(line["points"])))), 0.05)
            self.assertLessEqual(float(np.max(np.linalg.norm(line["points"] - [28, 0, 0], axis=1))), 10.0 + 1e-6)
            np.testing.assert_allclose(line["k1"], 1.0 / 8.0, rtol=0.02)
            np.testing.assert_array_equal(line["points"][line["seed_index"]], line["seed"])
            seg = np.linalg.norm(np.diff(line["points"], axis=0), axis=1).sum()
            if line["loop"]:  # a closed line whose ends lie within the closure distance
                seg += np.linalg.norm(line["points"][-1] - line["points"][0])
                self.assertTrue(line["closed"])
            self.assertAlmostEqual(line["length"], seg, places=6)
            self.assertIn(
                line["forward_stop"], ("left-patch", "too-close", "closed", "retraced", "none", "stalled", "umbilic")
            )

    def test_empty_result_says_why(self):
        lines = loc.streamlines(T.render_torus(), (0, 0, 12), radius=2, sigma=1.0, iso=-500.0, origin=T.ORIGIN)
        self.assertEqual(len(lines), 0)
        self.assertTrue(lines.summaries["max"]["empty_reason"])


def circle(radius, n, k1, k2, family="max", closed=True, centre=(0.0, 0.0, 0.0)):
    t = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
    points = np.stack([radius * np.cos(t), radius * np.sin(t), np.zeros(n)], axis=1) + np.asarray(centre)
    return {
        "points": points,
        "normals": np.tile([0.0, 0.0, 1.0], (n, 1)),
        "k1": np.full(n, k1),
        "k2": np.full(n, k2),
        "family": family,
        "closed": closed,
    }


class Features(unittest.TestCase):
    def test_closed_hyperbolic_circle(self):
        # A closed circle of radius 5 mm in the plane with normal z: it winds once (2 pi), its mean radius is 5.
        f = loc.candidate_features([circle(5.0, 200, 0.1, -0.05)], (0, 0, 0))
        self.assertEqual(f["best_streamline"], 0)
        self.assertEqual(f["selected"], [0])
        self.assertAlmostEqual(f["winding_angle"], 2 * math.pi, places=6)
        self.assertAlmostEqual(f["mean_radius_mm"], 5.0, places=9)
        self.assertAlmostEqual(f["hyperbolic_percentage"], 100.0)
        self.assertTrue(f["closed"])
        # the line's length is measured along its points; its ends lie one chord apart (closer than the closure
        # distance), so it is a loop and the closing chord counts too: 200 chords
        self.assertAlmostEqual(f["arc_length_mm"], 200 * 2 * 5.0 * math.sin(math.pi / 200), places=6)
        self.assertEqual(f["selected_loops"], 1)
        self.assertAlmostEqual(f["loop_gap_mm"], 2 * 5.0 * math.sin(math.pi / 200), places=9)
        self.assertTrue(set(loc.FEATURE_NAMES) <= set(f))

    def test_selection(self):
        # Elliptic lines (k1 k2 > 0) are not selected; of the hyperbolic ones the larger circle winds as much but
        # is chosen by hyperbolic count; min-family lines are ignored when the max family is examined.
        lines = [
            circle(3.0, 100, 0.2, 0.1),
            circle(4.0, 150, 0.2, -0.1),
            circle(6.0, 60, 0.2, -0.1, family="min"),
        ]
        f = loc.candidate_features(lines, (0, 0, 0), number_selected=3)
        self.assertEqual(f["selected"], [1])
        self.assertEqual(f["best_streamline"], 1)
        self.assertAlmostEqual(f["mean_radius_mm"], 4.0, places=9)
        g = loc.candidate_features(lines, (0, 0, 0), family="min")
        self.assertEqual(g["best_streamline"], 2)
        none = loc.candidate_features(lines[:1], (0, 0, 0))
        self.assertEqual(none["best_streamline"], -1)
        self.assertEqual(none["winding_angle"], 0.0)

    def test_features_of_traced_lines(self):
        lines = loc.streamlines(T.render_torus(), (28, 0, 0), sigma=1.0, iso=-500.0, origin=T.ORIGIN)
        f = loc.candidate_features(lines, (28, 0, 0), minimum_hyperbolic_percentage=0.0)
        self.assertGreaterEqual(f["best_streamline"], 0)
        best = lines[f["best_streamline"]]
        self.assertEqual(best["family"], "max")
        # The features of the best line, recomputed here from its arrays (paper 5.1, 5.2 definitions).
        hyperbolic = 100.0 * np.count_nonzero(best["k1"] * best["k2"] < 0) / len(best["k1"])
        self.assertAlmostEqual(f["hyperbolic_percentage"], hyperbolic, places=9)
        centroid = best["points"].mean(axis=0)
        self.assertAlmostEqual(f["mean_radius_mm"], np.linalg.norm(best["points"] - centroid, axis=1).mean(), places=9)
        self.assertAlmostEqual(f["line_mean_k1"], best["k1"].mean(), places=9)
        self.assertAlmostEqual(f["arc_length_mm"], best["length"], places=9)


if __name__ == "__main__":
    unittest.main()
