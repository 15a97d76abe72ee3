# The README's Python example (executed as written by the test pythonReadmeExample).
# Run from the repository with: PYTHONPATH=build/python /usr/bin/python3 -P python/README-example.py
# (-P: the script folder python/ holds the package sources, which must not shadow the built package)
import numpy as np

import linesofcurvature as loc

# A synthetic CT colonography scan with 4 known polyps (NumPy array indexed [z, y, x], HU) and its truth.
volume, truth = loc.phantom(seed=5, polyps=4)
print(volume, "-", len(truth["polyps"]), "polyps")

# The whole CAD run: lumen, candidates, lines of curvature, features, score, marks (LPS mm).
result = loc.detect(volume)
for mark in result["marks"]:
    print("mark %2d at (%7.1f, %7.1f, %7.1f) mm, %.1f mm, score %.2f" % (mark["id"], *mark["position"], mark["diameter_mm"], mark["score"]))

# Curvature of the colon wall (-650 HU) near the first polyp, projected onto the surface first.
polyp = truth["polyps"][0]
wall = loc.curvature(volume, [polyp["centre"]], project=True)
print("k1 %.3f, k2 %.3f 1/mm (%s)" % (wall["k1"][0], wall["k2"][0], wall["status"][0]))

# Lines of curvature on its 16 mm patch, and their features (winding angle in rad, mean radius in mm).
lines = loc.streamlines(volume, wall["points"][0])
features = loc.candidate_features(lines, wall["points"][0])
print("%d lines, winding angle %.2f rad, mean radius %.1f mm" % (len(lines), features["winding_angle"], features["mean_radius_mm"]))
assert np.all(np.isfinite(lines[0]["points"]))
