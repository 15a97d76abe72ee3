"""Shared pieces of the Python tests: the analytic torus of the C++ tests, and the tools' locations."""

import math
import os
import shutil
import tempfile

import numpy as np

# The C++ tests' torus (test/itkAnalyticVolumes.h, test/itkIsoSurfaceEvaluatorGTest.cxx): ring radius 20 mm,
# tube radius 8 mm about the z axis through the origin, 64 x 64 x 26 voxels of 1 mm from (-31.5, -31.5, -12.5),
# f = low + (high - low) erfc(phi / (sqrt(2) w)) / 2 with w = 1 mm, low -1000, high 0 (tissue inside).
R_RING = 20.0
R_TUBE = 8.0
SHAPE_ZYX = (26, 64, 64)
ORIGIN = (-31.5, -31.5, -12.5)


def torus_phi(p):
    p = np.asarray(p, dtype=float)
    return np.hypot(np.hypot(p[..., 0], p[..., 1]) - R_RING, p[..., 2]) - R_TUBE


class NormalNoise:
    """The C++ tests' deterministic standard normal numbers (test/itkAnalyticVolumes.h): xorshift64* and
    Box-Muller, here with Python integers masked to 64 bits."""

    MASK = (1 << 64) - 1
    MULTIPLIER = 2685821657736338717

    def __init__(self, seed):
        self.state = (seed * self.MULTIPLIER + 1) & self.MASK
        self.spare = None

    def bits(self):
        s = self.state
        s ^= s >> 12
        s ^= (s << 25) & self.MASK
        s ^= s >> 27
        self.state = s
        return (s * self.MULTIPLIER) & self.MASK

    def next(self):
        if self.spare is not None:
            value, self.spare = self.spare, None
            return value
        u1 = ((self.bits() >> 11) + 0.5) / 9007199254740992.0
        u2 = ((self.bits() >> 11) + 0.5) / 9007199254740992.0
        m = math.sqrt(-2.0 * math.log(u1))
        self.spare = m * math.sin(2.0 * 3.14159265358979323846 * u2)
        return m * math.cos(2.0 * 3.14159265358979323846 * u2)


def render_torus(spacing=(1.0, 1.0, 1.0), origin=ORIGIN, direction=np.eye(3), shape=SHAPE_ZYX, edge=1.0, noise=0.0, seed=1):
    """The torus as a [z, y, x] float32 array, rendered the way the C++ tests render it (the same voxels,
    noise included: one normal number per voxel in buffer order)."""
    k, j, i = np.meshgrid(*(np.arange(n, dtype=float) for n in shape), indexing="ij")
    index = np.stack([i, j, k], axis=-1) * np.asarray(spacing)
    points = np.asarray(origin) + index @ np.asarray(direction, dtype=float).T
    phi = torus_phi(points)
    erfc = np.frompyfunc(math.erfc, 1, 1)
    values = -1000.0 + 1000.0 * 0.5 * erfc(phi / (math.sqrt(2.0) * edge)).astype(float)
    if noise > 0.0:
        random = NormalNoise(seed)
        values = values + noise * np.array([random.next() for _ in range(values.size)]).reshape(values.shape)
    return values.astype(np.float32)


def torus_surface(phi, theta, offset=0.0):
    r = R_TUBE + offset
    return np.array(
        [(R_RING + r * math.cos(theta)) * math.cos(phi), (R_RING + r * math.cos(theta)) * math.sin(phi), r * math.sin(theta)]
    )


def torus_truth(p):
    """k1, k2 and e1 of the level set of phi through p (the module's sign: convex tissue k > 0)."""
    x, y, z = p
    rho = math.hypot(x, y)
    tube = math.hypot(rho - R_RING, z)
    cos_theta = (rho - R_RING) / tube
    k1 = 1.0 / tube
    k2 = cos_theta / (R_RING + tube * cos_theta)
    e2 = np.array([-y / rho, x / rho, 0.0])
    n = np.array([(rho - R_RING) / tube * x / rho, (rho - R_RING) / tube * y / rho, z / tube])
    return k1, k2, np.cross(n, e2)


def line_angle_degrees(a, b):
    c = abs(float(np.dot(a, b))) / (np.linalg.norm(a) * np.linalg.norm(b))
    return math.degrees(math.acos(min(1.0, c)))


def tool(variable):
    """A program the CTest registration passes in the environment (None when run by hand without it)."""
    path = os.environ.get(variable)
    return path if path and os.path.exists(path) else None


def workdir(name):
    """A fresh folder for a test's files (under LOC_TEST_WORKDIR when set)."""
    base = os.environ.get("LOC_TEST_WORKDIR")
    if base:
        path = os.path.join(base, name)
        shutil.rmtree(path, ignore_errors=True)
        os.makedirs(path)
        return path
    return tempfile.mkdtemp(prefix="loc-" + name + "-")
