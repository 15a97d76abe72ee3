"""Curvature at points through Python: the torus accuracy figures of the C++ tests (test/itkIsoSurfaceEvaluatorGTest.cxx)
reproduced, the volume geometry honoured, an itk.Image-like object accepted, and the GIL released."""

import math
import os
import subprocess
import sys
import threading
import time
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import loc_test_support as T  # noqa: E402

import linesofcurvature as loc  # noqa: E402


def surface_grid():
    """The 24 x 24 points of the true torus surface the C++ evaluator test uses."""
    return np.array(
        [T.torus_surface(2 * math.pi * (a + 0.3) / 24, 2 * math.pi * (b + 0.1) / 24) for a in range(24) for b in range(24)]
    )


def errors(result, points):
    k1 = k2 = angle = 0.0
    for i, p in enumerate(points):
        t1, t2, e1 = T.torus_truth(p)
        k1 += abs(result["k1"][i] - t1) / t1
        k2 += abs(result["k2"][i] - t2) / t1
        angle += T.line_angle_degrees(result["e1"][i], e1)
    n = len(points)
    return k1 / n, k2 / n, angle / n


class TorusAccuracy(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.array = T.render_torus()
        cls.volume = loc.Volume(cls.array, spacing=(1, 1, 1), origin=T.ORIGIN)

    def test_rendering_matches_the_cpp_test_volume(self):
        # The NumPy rendering is the C++ tests' volume (itkMakeTestVolume torus writes it): same voxels.
        maker = T.tool("LOC_MAKE_TEST_VOLUME")
        if maker is None:
            self.skipTest("LOC_MAKE_TEST_VOLUME not set")
        path = os.path.join(T.workdir("render"), "torus.nrrd")
        subprocess.run([maker, "torus", path], check=True)
        cpp = loc.read_volume(path)
        self.assertEqual(cpp.array.shape, T.SHAPE_ZYX)
        np.testing.assert_allclose(cpp.origin, T.ORIGIN)
        self.assertLess(float(np.max(np.abs(cpp.array - self.array))), 1e-3)

    def test_points_on_the_true_surface(self):
        # C++: linear 0.30 % / 0.10 % / 0.17 deg, cubic 0.29 % / 0.09 % / 0.15 deg; bars 0.5 %, 0.2 %, 0.3 deg.
        points = surface_grid()
        for mode in ("linear", "cubic"):
            r = loc.curvature(self.volume, points, sigma=1.0, interpolation=mode)
            self.assertTrue(np.all(r["status"] == "ok"), mode)
            k1, k2, angle = errors(r, points)
            print("\n%s (Python): k1 %.3f %%, k2 %.3f %%, e1 %.3f deg" % (mode, 100 * k1, 100 * k2, angle))
            self.assertLessEqual(k1, 0.005)
            self.assertLessEqual(k2, 0.002)
            self.assertLessEqual(angle, 0.3)
            # Conventions: the normal points out of the tube (into the air), k1 >= k2, e1 x e2 = N.
            for i, p in enumerate(points):
                c = np.array([p[0], p[1], 0.0]) * (T.R_RING / math.hypot(p[0], p[1]))
                outward = (p - c) / np.linalg.norm(p - c)
                self.assertGreater(np.dot(r["normal"][i], outward), 0.999)
                np.testing.assert_allclose(np.cross(r["e1"][i], r["e2"][i]), r["normal"][i], atol=1e-9)
            self.assertTrue(np.all(r["k1"] >= r["k2"]))

    def test_projection_lands_on_the_input_surface(self):
        # C++ bars: worst distance 0.05 mm linear, 0.01 mm cubic (sigma 2 mm, -500 HU level = phi 0).
        starts = np.array(
            [T.torus_surface(0.4 * a, 0.9 * a + 0.2, off) for a in range(16) for off in (-0.6, -0.2, 0.3, 0.7)]
        )
        for mode, bar in (("linear", 0.05), ("cubic", 0.01)):
            r = loc.curvature(self.volume, starts, sigma=2.0, iso=-500.0, interpolation=mode, project=True, search=5.0)
            self.assertTrue(np.all(r["status"] == "ok"), mode)
            worst = float(np.max(np.abs(T.torus_phi(r["points"]))))
            print("\n%s (Python): projection worst distance %.4f mm" % (mode, worst))
            self.assertLessEqual(worst, bar)

    def test_status_of_points_without_an_answer(self):
        r = loc.curvature(self.volume, [[500.0, 0.0, 0.0], [29.5, 0.0, 0.0]], sigma=1.0, project=True, iso=-500.0, search=0.5)
        self.assertEqual(list(r["status"]), ["outside", "no-surface"])
        self.assertEqual(list(r["k1"][:1]), [0.0])
        flat = loc.curvature(np.full((10, 10, 10), 40.0), [[4.0, 4.0, 4.0]])
        self.assertEqual(list(flat["status"]), ["flat"])
        self.assertEqual(float(flat["k1"][0]), 0.0)


def voxel_errors(result, array_shape, origin=T.ORIGIN):
    """The C++ filter test's measure (test/itkPrincipalCurvatureImageFilterGTest.cxx): voxels within 0.5 mm of the
    true surface and 6 voxels clear of the volume's edges, against the level set of phi through each voxel."""
    k, j, i = np.meshgrid(*(np.arange(n) for n in array_shape), indexing="ij")
    p = np.stack([i, j, k], axis=-1).astype(float) + np.asarray(origin)
    phi = T.torus_phi(p)
    index = np.stack([i, j, k], axis=-1)
    size = np.array(array_shape[::-1])
    inner = np.all((index >= 6) & (index <= size - 7), axis=-1)
    use = (np.abs(phi) <= 0.5) & inner
    assert np.all(result["status_code"][use] != 1), "voxels near the surface outside the band"
    x, y, z = p[use][:, 0], p[use][:, 1], p[use][:, 2]
    rho = np.hypot(x, y)
    tube = np.hypot(rho - T.R_RING, z)
    cos_theta = (rho - T.R_RING) / tube
    k1, k2 = 1.0 / tube, cos_theta / (T.R_RING + tube * cos_theta)
    e2 = np.stack([-y / rho, x / rho, np.zeros_like(x)], axis=1)
    n = np.stack([cos_theta * x / rho, cos_theta * y / rho, z / tube], axis=1)
    e1 = np.cross(n, e2)
    got = result["e1"][use].astype(float)
    cosine = np.abs(np.sum(got * e1, axis=1)) / (np.linalg.norm(got, axis=1) * np.linalg.norm(e1, axis=1))
    angle = np.degrees(np.arccos(np.minimum(1.0, cosine)))
    return (
        float(np.mean(np.abs(result["k1"][use] - k1) / k1)),
        float(np.mean(np.abs(result["k2"][use] - k2) / k1)),
        float(np.mean(angle)),
        int(use.sum()),
    )


class TorusVoxelAccuracy(unittest.TestCase):
    """The per-voxel filter's torus figures of the C++ tests, whole volume and narrow band."""

    def test_noise_free_sigma_one(self):
        # C++ (README): whole volume 0.32 % / 0.063 % / 0.108 deg, narrow band 0.25 % / 0.065 % / 0.109 deg.
        array = T.render_torus()
        for band in (False, True):
            r = loc.curvature_image(array, sigma=1.0, narrow_band=band, iso=-500.0, origin=T.ORIGIN)
            k1, k2, angle, count = voxel_errors(r, array.shape)
            print("\n%s torus sigma 1 (Python): k1 %.3f %%, k2 %.3f %%, e1 %.3f deg over %d voxels"
                  % ("narrow band" if band else "whole volume", 100 * k1, 100 * k2, angle, count))
            self.assertGreater(count, 1000)
            self.assertLessEqual(k1, 0.005)
            self.assertLessEqual(k2, 0.002)
            self.assertLessEqual(angle, 0.3)
            if band:
                self.assertLess(r["computed_voxels"], array.size / 2)
                self.assertTrue(np.all(r["k1"][r["status_code"] == 1] == 0.0))

    def test_noisy_sigma_two(self):
        # C++ (README): white noise 50 (1/20 of the contrast), sigma 2 mm: 2.55 % / 1.03 deg whole volume,
        # 2.53 % / 1.03 deg narrow band (band radius 2); bars 3 %, 1.2 deg.  The noise is the C++ tests' own.
        array = T.render_torus(noise=50.0, seed=7)
        for band in (False, True):
            r = loc.curvature_image(array, sigma=2.0, narrow_band=band, iso=-500.0, band_radius=2, origin=T.ORIGIN)
            k1, _, angle, count = voxel_errors(r, array.shape)
            print("\n%s noisy torus sigma 2 (Python): k1 %.3f %%, e1 %.3f deg over %d voxels"
                  % ("narrow band" if band else "whole volume", 100 * k1, angle, count))
            self.assertGreater(count, 1000)
            self.assertLessEqual(k1, 0.03)
            self.assertLessEqual(angle, 1.2)


class Geometry(unittest.TestCase):
    """Spacing, origin and direction cosines are honoured: a rotated, anisotropic grid of the same torus gives
    the same curvatures at the same physical points."""

    def test_rotated_anisotropic_grid(self):
        a = math.radians(30.0)
        direction = np.array([[math.cos(a), -math.sin(a), 0.0], [math.sin(a), math.cos(a), 0.0], [0.0, 0.0, 1.0]])
        spacing = (0.8, 0.9, 1.2)
        shape = (24, 82, 82)
        centre_index = (np.array(shape[::-1]) - 1) / 2.0 * np.array(spacing)
        origin = -(direction @ centre_index)
        array = T.render_torus(spacing=spacing, origin=origin, direction=direction, shape=shape)
        points = surface_grid()[::5]
        r = loc.curvature(array, points, sigma=1.5, spacing=spacing, origin=origin, direction=direction)
        self.assertTrue(np.all(r["status"] == "ok"))
        k1, k2, angle = errors(r, points)
        print("\nrotated 30 deg, 0.8 x 0.9 x 1.2 mm, sigma 1.5 mm: k1 %.3f %%, k2 %.3f %%, e1 %.3f deg" % (100 * k1, 100 * k2, angle))
        self.assertLessEqual(k1, 0.01)
        self.assertLessEqual(angle, 0.6)

    def test_itk_image_like_object(self):
        # An object offering __array__ and ITK's GetSpacing / GetOrigin / GetDirection, as itk.Image does.
        class FakeItkImage:
            def __init__(self, array):
                self._array = array

            def __array__(self, dtype=None):
                return self._array

            def GetSpacing(self):
                return (1.0, 1.0, 1.0)

            def GetOrigin(self):
                return T.ORIGIN

            def GetDirection(self):
                return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]

        array = T.render_torus()
        points = surface_grid()[:20]
        a = loc.curvature(FakeItkImage(array), points, sigma=1.0)
        b = loc.curvature(loc.Volume(array, origin=T.ORIGIN), points, sigma=1.0)
        np.testing.assert_array_equal(a["k1"], b["k1"])
        np.testing.assert_array_equal(a["e1"], b["e1"])
        # and without geometry the grid is 1 mm from the origin: the same torus moved by -ORIGIN.
        c = loc.curvature(array, points - np.asarray(T.ORIGIN), sigma=1.0)
        np.testing.assert_allclose(c["k1"], b["k1"], rtol=1e-9)

    def test_dtype_is_converted(self):
        array = T.render_torus()
        points = surface_grid()[:10]
        a = loc.curvature(array.astype(np.float64), points, sigma=1.0, origin=T.ORIGIN)
        b = loc.curvature(array, points, sigma=1.0, origin=T.ORIGIN)
        np.testing.assert_array_equal(a["k1"], b["k1"])
        # a non-contiguous view ([z, y, x] sliced) is accepted as well
        big = np.zeros((26, 64, 128), dtype=np.float32)
        big[:, :, ::2] = array
        d = loc.curvature(big[:, :, ::2], points, sigma=1.0, origin=T.ORIGIN)
        np.testing.assert_array_equal(d["k1"], b["k1"])


class GilReleased(unittest.TestCase):
    def test_other_threads_run_while_cpp_computes(self):
        # The worker calls into C++ until 0.3 s have passed; the main thread ticks meanwhile.  With the GIL held
        # during the C++ part no tick could fall inside a call.
        array = T.render_torus()
        points = np.tile(surface_grid(), (100, 1))
        windows = []

        def work():
            begin = time.perf_counter()
            while time.perf_counter() - begin < 0.3:
                start = time.perf_counter()
                loc.curvature(array, points, sigma=2.0, origin=T.ORIGIN, interpolation="cubic")
                windows.append((start, time.perf_counter()))

        ticks = []
        worker = threading.Thread(target=work)
        worker.start()
        while worker.is_alive():
            ticks.append(time.perf_counter())
            time.sleep(0.001)
        worker.join()
        inside = [t for t in ticks if any(a + 0.005 < t < b - 0.005 for a, b in windows)]
        busy = sum(b - a for a, b in windows)
        print("\n%d C++ calls, %.3f s, %d ticks of the main thread during them" % (len(windows), busy, len(inside)))
        self.assertGreater(len(inside), 10)


if __name__ == "__main__":
    unittest.main()
