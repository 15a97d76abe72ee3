"""itk.PrincipalCurvatureImageFilter on an analytic sphere: k1 = k2 = 1/R on the surface voxels (paper 4.2.1),
the shape index of a cap is 1 and the curvedness 1/R."""
import math
import sys

import itk
import numpy as np

radius = float(sys.argv[1]) if len(sys.argv) > 1 else 10.0
n = 48
z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(float) - (n - 1) / 2.0
phi = np.sqrt(x * x + y * y + z * z) - radius
erfc = np.frompyfunc(math.erfc, 1, 1)
array = (-1000.0 + 1000.0 * 0.5 * erfc(phi / math.sqrt(2.0)).astype(float)).astype(np.float32)  # tissue inside
image = itk.image_from_array(array)

curvature = itk.PrincipalCurvatureImageFilter.New(image, Sigma=1.0)
curvature.Update()
k = itk.array_from_image(curvature.GetCurvatureOutput())  # [z, y, x, 2]: k1, k2 in 1/mm
status = itk.array_from_image(curvature.GetStatusOutput())
# itk::LinesOfCurvature::GeometryStatus: on a sphere k1 = k2, so most surface voxels are umbilic (3), where the
# curvatures are defined and only the directions are not; valid (0) ones count as well.
VALID, UMBILIC = 0, 3
shell = (np.abs(phi) < 0.5) & ((status == VALID) | (status == UMBILIC))
assert shell.sum() > 1000, shell.sum()
k1 = k[..., 0][shell]
k2 = k[..., 1][shell]
truth = 1.0 / (radius + phi[shell])
error1 = np.mean(np.abs(k1 - truth) / truth)
error2 = np.mean(np.abs(k2 - truth) / truth)
print("sphere R %.1f: mean |dk1|/k %.3f %%, |dk2|/k %.3f %%" % (radius, 100 * error1, 100 * error2))
assert error1 < 0.01 and error2 < 0.01, (error1, error2)
assert np.all(k1 >= k2)

shape_index = itk.ShapeIndexImageFilter.New(curvature.GetCurvatureOutput())
curvedness = itk.CurvednessImageFilter.New(curvature.GetCurvatureOutput())
shape_index.Update()
curvedness.Update()
si = itk.array_from_image(shape_index.GetOutput())[shell]
cv = itk.array_from_image(curvedness.GetOutput())[shell]
assert np.mean(si) > 0.99, np.mean(si)
assert abs(np.mean(cv) * radius - 1.0) < 0.02, np.mean(cv)
