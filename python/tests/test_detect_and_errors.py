"""Phantom and detect through Python against polyp-cad (same voxels, same marks from a DICOM folder), and bad
input: ValueError / RuntimeError with a useful message, never a crash."""

import json
import os
import pathlib
import subprocess
import sys
import textwrap
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import loc_test_support as T  # noqa: E402

import linesofcurvature as loc  # noqa: E402

SEED = 7
SIZE = (256, 256, 160)  # a smaller scan than the default, same voxel size: a few seconds per run
PHANTOM = dict(seed=SEED, size=SIZE, polyps=4)


class PhantomAndDetect(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cad = T.tool("LOC_POLYP_CAD")
        cls.dir = T.workdir("detect")
        cls.volume, cls.truth = loc.phantom(**PHANTOM)

    def need_cad(self):
        if self.cad is None:
            self.skipTest("LOC_POLYP_CAD not set")

    def test_phantom_matches_the_command_line(self):
        self.need_cad()
        out = os.path.join(self.dir, "nrrd")
        subprocess.run(
            [self.cad, "phantom", "--out", out, "--seed", str(SEED), "--size", "%d,%d,%d" % SIZE, "--polyps", "4", "--format", "nrrd"],
            check=True,
            capture_output=True,
        )
        cli = loc.read_volume(pathlib.Path(out) / "volume.nrrd")  # path-like accepted
        self.assertEqual(self.volume.shape, (SIZE[2], SIZE[1], SIZE[0]))  # [z, y, x]
        np.testing.assert_array_equal(cli.array, self.volume.array)
        np.testing.assert_allclose(cli.spacing, self.volume.spacing)
        np.testing.assert_allclose(cli.origin, self.volume.origin, atol=1e-9)
        with open(os.path.join(out, "truth.json")) as f:
            self.assertEqual(json.load(f), self.truth)
        self.assertEqual(len(self.truth["polyps"]), 4)

    def test_randomized_phantom_matches_the_command_line(self):
        self.need_cad()
        out = os.path.join(self.dir, "randomized")
        subprocess.run(
            [self.cad, "phantom", "--out", out, "--seed", "12", "--randomize", "--stratum", "sagittal", "--max-voxels", "3", "--format", "nrrd"],
            check=True,
            capture_output=True,
        )
        volume, truth = loc.phantom(seed=12, randomize=True, stratum="sagittal", max_voxels=3)
        cli = loc.read_volume(os.path.join(out, "volume.nrrd"))
        np.testing.assert_array_equal(cli.array, volume.array)
        np.testing.assert_allclose(cli.direction, volume.direction, atol=1e-12)
        np.testing.assert_allclose(cli.origin, volume.origin, atol=1e-9)
        with open(os.path.join(out, "truth.json")) as f:
            self.assertEqual(json.load(f), truth)
        self.assertEqual(truth["conditions"]["plane"], "sagittal")
        np.testing.assert_allclose(np.asarray(volume.direction).reshape(9), truth["direction"], atol=1e-12)
        names = [name for name, _ in loc.phantom_strata()]
        self.assertIn("low-dose", names)
        self.assertIn("any", names)
        with self.assertRaises(RuntimeError) as caught:
            loc.phantom(randomize=True, stratum="noisy")
        self.assertIn("unknown phantom stratum", str(caught.exception))

    def test_detect_on_dicom_matches_the_command_line(self):
        self.need_cad()
        series = os.path.join(self.dir, "dicom-scan")
        subprocess.run(
            [self.cad, "phantom", "--out", series, "--seed", str(SEED), "--size", "%d,%d,%d" % SIZE, "--polyps", "4"],
            check=True,
            capture_output=True,
        )
        folder = os.path.join(series, "dicom")
        result = loc.detect(folder, threads=2)
        cli_out = os.path.join(self.dir, "cli-detect")
        subprocess.run([self.cad, "detect", "--dicom", folder, "--out", cli_out, "--quiet"], check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(cli_out, "marks.json")) as f:
            cli = json.load(f)
        self.assertGreater(len(result["marks"]), 0)
        self.assertEqual(result["lumen_channel_cuts"], [])  # no catheter channel in the fixed phantom
        self.assertEqual(len(result["marks"]), len(cli["marks"]))
        for mine, theirs in zip(result["marks"], cli["marks"]):
            self.assertEqual(mine["id"], theirs["id"])
            np.testing.assert_allclose(mine["position"], theirs["position"], atol=0.0006)
            self.assertAlmostEqual(mine["diameter_mm"], theirs["diameter_mm"], delta=0.006)
            self.assertAlmostEqual(mine["score"], theirs["score"], places=9)
        for key in ("patient_id", "study_instance_uid", "series_instance_uid", "frame_of_reference_uid"):
            self.assertTrue(result[key])
            self.assertEqual(result[key], cli[key])
        # Marks are real: polyps >= 6 mm with a mark within the polyp's diameter of its centre.
        large = [p for p in self.truth["polyps"] if p["diameter"] >= 6.0]
        found = sum(
            1
            for p in large
            if min(np.linalg.norm(np.subtract(m["position"], p["centre"])) for m in result["marks"]) < p["diameter"]
        )
        self.assertGreaterEqual(found, 1)
        print(
            "\ndetect on DICOM: %d candidates, %d marks (%d of %d polyps >= 6 mm found), identical to polyp-cad detect"
            % (len(result["candidates"]), len(result["marks"]), found, len(large))
        )

    def test_detect_on_an_array_is_thread_count_independent(self):
        one = loc.detect(self.volume, threads=1, streamlines=True)
        two = loc.detect(np.asarray(self.volume), threads=2, streamlines=True,
                         spacing=self.volume.spacing, origin=self.volume.origin)
        self.assertEqual(one["marks"], two["marks"])
        self.assertEqual(len(one["candidates"]), len(two["candidates"]))
        for a, b in zip(one["candidates"], two["candidates"]):
            self.assertEqual(a["features"], b["features"])
            self.assertEqual(len(a["streamlines"]), len(b["streamlines"]))
        # the candidate features recomputed from the returned lines are the pipeline's
        c = max(one["candidates"], key=lambda c: c["score"])
        f = loc.candidate_features(c["streamlines"], c["position"])
        for key in ("winding_angle", "mean_radius_mm", "hyperbolic_percentage", "best_streamline"):
            self.assertAlmostEqual(f[key], c["features"][key], places=9)
        # electronic cleansing: auto by default and reported; off does not run it
        self.assertEqual(one["cleansing"]["mode"], "auto")
        self.assertTrue(one["cleansing"]["ran"])
        self.assertGreaterEqual(one["cleansing"]["cleansed_volume_ml"], 0.0)
        off = loc.detect(self.volume, cleansing="off")
        self.assertFalse(off["cleansing"]["ran"])
        self.assertEqual(off["cleansing"]["cleansed_voxels"], 0)
        features = loc.detect(self.volume, scoring="paper", threshold=4.0)
        self.assertEqual(features["scoring"], "paper")
        self.assertEqual(features["operating_point"], "threshold=4")
        for m in features["marks"]:
            self.assertGreaterEqual(m["score"], 4.0)


class BadInput(unittest.TestCase):
    """Every call raises ValueError (bad argument) or RuntimeError (the library's one-line message)."""

    @classmethod
    def setUpClass(cls):
        cls.torus = loc.Volume(T.render_torus(), origin=T.ORIGIN)
        cls.dir = T.workdir("bad")

    def expect(self, error, words, call, *args, **kwargs):
        with self.assertRaises(error) as caught:
            call(*args, **kwargs)
        message = str(caught.exception)
        self.assertIn(words, message)
        self.assertNotIn("\n", message)
        self.assertNotIn("ITK ERROR", message)

    def test_volumes(self):
        p = [[28.0, 0.0, 0.0]]
        self.expect(ValueError, "3-D", loc.curvature, np.zeros((4, 4)), p)
        self.expect(ValueError, "at least 2 voxels", loc.curvature, np.zeros((1, 4, 4)), p)
        nan = T.render_torus()
        nan[3, 4, 5] = np.nan
        self.expect(ValueError, "not a finite number", loc.curvature, nan, p)
        self.expect(ValueError, "spacing", loc.curvature, self.torus.array, p, spacing=(1, 0, 1))
        self.expect(ValueError, "spacing", loc.curvature, self.torus.array, p, spacing=(1, 1))
        self.expect(ValueError, "singular", loc.curvature, self.torus.array, p, direction=np.zeros((3, 3)))
        self.expect(ValueError, "numeric", loc.curvature, np.array([["a"]]), p)
        self.expect(ValueError, "None", loc.curvature, None, p)

    def test_arguments(self):
        v = self.torus
        self.expect(ValueError, "shape (n, 3)", loc.curvature, v, [[1.0, 2.0]])
        self.expect(ValueError, "sigma", loc.curvature, v, [[28.0, 0, 0]], sigma=0)
        self.expect(ValueError, "linear|cubic", loc.curvature, v, [[28.0, 0, 0]], interpolation="quintic")
        self.expect(ValueError, "band_radius", loc.curvature_image, v, band_radius=17)
        self.expect(ValueError, "sigma", loc.curvature_image, v, sigma=-1.0)
        self.expect(ValueError, "maximum_streamlines", loc.streamlines, v, (28, 0, 0), maximum_streamlines=0)
        self.expect(ValueError, "max|min|both", loc.streamlines, v, (28, 0, 0), family="all")
        self.expect(ValueError, "euler|rk2|rk4", loc.streamlines, v, (28, 0, 0), integrator="rk5")
        self.expect(ValueError, "radius", loc.streamlines, v, (28, 0, 0), radius=0)
        self.expect(ValueError, "center", loc.streamlines, v, (28, 0))
        self.expect(ValueError, "center", loc.streamlines, v, (np.nan, 0, 0))
        self.expect(RuntimeError, "outside the image", loc.streamlines, v, (200, 0, 0))
        self.expect(ValueError, "missing 'points'", loc.candidate_features, [{"k1": [1.0]}], (0, 0, 0))
        self.expect(ValueError, "family", loc.candidate_features, [{"points": np.zeros((1, 3)), "k1": [0.0], "k2": [0.0], "family": "x"}], (0, 0, 0))
        self.expect(ValueError, "one value per point", loc.candidate_features, [{"points": np.zeros((2, 3)), "k1": [0.0], "k2": [0.0], "family": "max"}], (0, 0, 0))
        self.expect(ValueError, "0..100", loc.candidate_features, [], (0, 0, 0), minimum_hyperbolic_percentage=120)
        self.expect(ValueError, "scoring", loc.detect, v, scoring="magic")
        self.expect(ValueError, "cleansing", loc.detect, v, cleansing="always")
        self.expect(ValueError, "size", loc.phantom, size=(4, 64, 64))

    def test_library_errors(self):
        self.expect(RuntimeError, "no such file", loc.read_volume, os.path.join(self.dir, "nothere.nrrd"))
        self.expect(RuntimeError, "no such file", loc.detect, os.path.join(self.dir, "nothere"))
        empty = os.path.join(self.dir, "empty")
        os.makedirs(empty, exist_ok=True)
        with open(os.path.join(empty, "note.txt"), "w") as f:
            f.write("not DICOM")
        with self.assertRaises(RuntimeError):
            loc.read_volume(empty)
        self.expect(RuntimeError, "no air in the volume", loc.detect, np.full((40, 40, 40), 40.0))
        self.expect(RuntimeError, "too thin to analyse", loc.detect, np.full((3, 40, 40), -1000.0))
        # Tissue with one gas bubble of about 0.5 mL: no lumen, and the cause on one line.
        z, y, x = np.mgrid[:48, :48, :48]
        bubble = np.where((x - 24) ** 2 + (y - 24) ** 2 + (z - 24) ** 2 <= 25, -1000.0, 40.0)
        self.expect(RuntimeError, "no colon lumen: the largest air component inside the body (", loc.detect, bubble)
        self.expect(RuntimeError, "mm3) was dropped as too small (below 2000.0 mm3)", loc.detect, bubble)
        self.expect(RuntimeError, "too small", loc.phantom, size=(64, 64, 64), spacing=(1, 1, 1))
        with open(os.path.join(self.dir, "model.json"), "w") as f:
            f.write("{ not json")
        with self.assertRaises(RuntimeError):
            loc.detect(self.torus, model=os.path.join(self.dir, "model.json"))

    def test_never_a_crash(self):
        # The same bad calls in a child interpreter: it must end normally (a crash would kill it by a signal).
        script = textwrap.dedent(
            """
            import numpy as np, linesofcurvature as loc
            calls = [
                lambda: loc.curvature(np.zeros((2, 2, 2)), np.full((3, 3), np.inf), project=True),
                lambda: loc.streamlines(np.zeros((2, 2, 2)), (0, 0, 0)),
                lambda: loc.streamlines(np.random.default_rng(1).normal(size=(8, 8, 8)), (3, 3, 3), radius=1000),
                lambda: loc.candidate_features([{"points": np.zeros((0, 3)), "k1": [], "k2": [], "family": "max"}], (0, 0, 0)),
                lambda: loc.detect(np.zeros((3, 3, 3))),
                lambda: loc.phantom(size=(8, 8, 8), spacing=(0.05, 0.05, 0.05)),
            ]
            for call in calls:
                try:
                    call()
                except (ValueError, RuntimeError) as e:
                    print(type(e).__name__, e)
            print("survived")
            """
        )
        done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("survived", done.stdout)


if __name__ == "__main__":
    unittest.main()
