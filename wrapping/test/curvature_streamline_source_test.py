"""itk.CurvatureStreamlineSource on the analytic torus of the C++ tests (ring 20 mm, tube 8 mm): lines of
curvature in a 16 mm patch (paper 4.2.2-4.2.3) and their features (paper 5)."""
import math

import itk
import numpy as np

shape = (26, 64, 64)  # [z, y, x]
origin = (-31.5, -31.5, -12.5)
k, j, i = np.mgrid[0 : shape[0], 0 : shape[1], 0 : shape[2]].astype(float)
x, y, z = i + origin[0], j + origin[1], k + origin[2]
phi = np.hypot(np.hypot(x, y) - 20.0, z) - 8.0
erfc = np.frompyfunc(math.erfc, 1, 1)
array = (-1000.0 + 1000.0 * 0.5 * erfc(phi / math.sqrt(2.0)).astype(float)).astype(np.float32)
image = itk.image_from_array(array)
image.SetOrigin(origin)

source = itk.CurvatureStreamlineSource[type(image)].New()
source.SetInput(image)
source.SetIsoValue(-500.0)
source.SetSigma(1.0)
source.SetCenter([28.0, 0.0, 0.0])
source.SetRadius(16.0)
source.Update()
lines = source.GetOutput()
text = str(lines)  # PrintSelf: "Streamlines: N" and per-family counts
count = int(text.split("Streamlines: ")[1].split()[0])
print("torus patch: %d streamlines" % count)
assert count > 10, text

calculator = itk.PolypCandidateFeatureCalculator.New()
calculator.SetStreamlineSet(lines)
calculator.SetCandidateCenter([28.0, 0.0, 0.0])
calculator.SetMinimumHyperbolicPercentage(0.0)
calculator.Compute()
print(calculator)
