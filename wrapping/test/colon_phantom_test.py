"""itk.ColonPhantomImageSource: a small synthetic CT colonography scan, deterministic for a seed, with its
truth written as JSON."""
import json
import sys

import itk
import numpy as np

truth_file = sys.argv[1]
ImageType = itk.Image[itk.F, 3]


def make(seed):
    source = itk.ColonPhantomImageSource[ImageType].New()
    source.SetSeed(seed)
    source.SetSize([160, 160, 100])
    source.SetSpacing([1.5, 1.5, 3.0])
    source.SetNumberOfPolyps(3)
    source.Update()
    return source, itk.array_from_image(source.GetOutput())


source, a = make(4)
_, b = make(4)
_, c = make(5)
assert a.shape == (100, 160, 160), a.shape  # [z, y, x]
assert np.array_equal(a, b)
assert not np.array_equal(a, c)
assert (a < -900).mean() > 0.05  # lumen and outside air
assert (a > -200).mean() > 0.2  # body
source.WriteTruth(truth_file)
with open(truth_file) as f:
    truth = json.load(f)
assert len(truth["polyps"]) == 3, truth
print("phantom: %d polyps, %d mimics" % (len(truth["polyps"]), len(truth["mimics"])))
