"""Lines of curvature for polyp detection in CT colonography (Zhao et al., IEEE TVCG 2006).

Python bindings of the LinesOfCurvature ITK module: principal curvatures of a CT volume's iso-surface
at points (paper section 4.2.1), lines of curvature traced on it (4.2.2-4.2.3), the features of those
lines around a polyp candidate (5), a synthetic colon phantom, and the whole computer-aided detection
run on a DICOM folder or a volume (6.1).

Conventions
-----------
* A volume is a 3-D NumPy array indexed ``[z, y, x]`` -- ITK's buffer order, the order
  ``itk.GetArrayFromImage`` returns -- plus ``spacing`` and ``origin`` given as ``(x, y, z)`` in mm and
  ``direction``, the 3 x 3 direction cosines (columns are the image's i, j, k axes in LPS).  Anything
  offering ``__array__`` and those three (as attributes, or as ``GetSpacing()``, ``GetOrigin()``,
  ``GetDirection()`` like an ``itk.Image``) is accepted; so is a plain array with the geometry given as
  keyword arguments (defaults: 1 mm spacing, origin 0, identity).
* Points are ``(x, y, z)`` in physical LPS mm; curvatures in 1/mm with k1 >= k2; the normal
  ``N = -grad f / |grad f|`` points from tissue into the air, so a polyp cap has k1, k2 > 0.
* Bad arguments raise ``ValueError``; failures of the C++ library (unreadable file, no colon lumen, ...)
  raise ``RuntimeError`` with the library's one-line message.  The GIL is released while C++ runs.
"""

import json as _json
import os as _os

import numpy as _np

from . import _linesofcurvature as _core

__all__ = [
    "Volume",
    "as_volume",
    "curvature",
    "curvature_image",
    "streamlines",
    "candidate_features",
    "phantom",
    "phantom_strata",
    "read_volume",
    "write_volume",
    "detect",
    "STATUS_NAMES",
    "FEATURE_NAMES",
]

#: Status words of :func:`curvature`, indexed by ``status_code``.
STATUS_NAMES = tuple(_core.STATUS_NAMES)
#: The candidate features the scoring model uses (keys of the feature dicts).
FEATURE_NAMES = tuple(_core.FEATURE_NAMES)


class Volume:
    """A scalar 3-D volume: ``array`` indexed [z, y, x] (float32), ``spacing`` and ``origin`` (x, y, z) in
    mm, ``direction`` the 3 x 3 direction cosines.  ``np.asarray(volume)`` gives the array."""

    def __init__(self, array, spacing=(1.0, 1.0, 1.0), origin=(0.0, 0.0, 0.0), direction=None):
        self.array = _np.ascontiguousarray(array, dtype=_np.float32)
        if self.array.ndim != 3:
            raise ValueError("volume: expected a 3-D array indexed [z, y, x], got %d dimensions" % self.array.ndim)
        self.spacing = _triple(spacing, "spacing")
        self.origin = _triple(origin, "origin")
        d = _np.eye(3) if direction is None else _np.asarray(direction, dtype=float)
        if d.size != 9:
            raise ValueError("direction: expected a 3 x 3 matrix, got %d numbers" % d.size)
        self.direction = d.reshape(3, 3)
        #: Decisions taken while reading (DICOM folders), one per line; empty otherwise.
        self.log = ""

    def __array__(self, dtype=None):
        return self.array if dtype is None else self.array.astype(dtype)

    @property
    def shape(self):
        return self.array.shape

    def _core_args(self):
        return self.array, list(self.spacing), list(self.origin), list(self.direction.ravel())

    def __repr__(self):
        return "Volume(shape=%s [z, y, x], spacing=%s, origin=%s)" % (self.array.shape, self.spacing, self.origin)


def _triple(value, name):
    try:
        t = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError("%s: expected 3 numbers (x, y, z), got %r" % (name, value)) from None
    if len(t) != 3:
        raise ValueError("%s: expected 3 numbers (x, y, z), got %d" % (name, len(t)))
    return t


def _geometry_of(obj, name):
    """spacing / origin / direction of an object: attribute, property or ITK-style GetX() method."""
    value = getattr(obj, name, None)
    if value is None:
        getter = getattr(obj, "Get" + name.capitalize(), None)
        value = getter() if callable(getter) else None
    elif callable(value):
        value = value()
    if value is None or name != "direction":
        return value
    try:
        d = _np.asarray(value, dtype=float)
        if d.size == 9:
            return d.reshape(3, 3)
    except (TypeError, ValueError):
        pass
    try:  # itk.Matrix
        import itk  # noqa: F401  (only when the object came from ITK's Python package)

        return _np.asarray(itk.array_from_matrix(value), dtype=float)
    except Exception:
        vnl = value.GetVnlMatrix()
        return _np.array([[vnl.get(r, c) for c in range(3)] for r in range(3)])


def as_volume(volume, spacing=None, origin=None, direction=None):
    """The :class:`Volume` of a Volume, an ``itk.Image``, any object with ``__array__`` and spacing / origin /
    direction, or a plain [z, y, x] array; explicit keyword arguments override the object's own geometry."""
    if isinstance(volume, Volume) and spacing is None and origin is None and direction is None:
        return volume
    if volume is None:
        raise ValueError("volume: expected an array or an image, got None")
    array = _np.asarray(volume)
    if array.dtype == object or not (_np.issubdtype(array.dtype, _np.number) or array.dtype == bool):
        raise ValueError("volume: expected a numeric array, got dtype %s" % array.dtype)
    s = spacing if spacing is not None else _geometry_of(volume, "spacing")
    o = origin if origin is not None else _geometry_of(volume, "origin")
    d = direction if direction is not None else _geometry_of(volume, "direction")
    return Volume(array, s if s is not None else (1.0, 1.0, 1.0), o if o is not None else (0.0, 0.0, 0.0), d)


def curvature(volume, points, sigma=2.0, iso=-650.0, interpolation="linear", project=False, search=None, **geometry):
    """Principal curvatures and directions of the iso-surface at points (paper 4.2.1).

    Parameters
    ----------
    volume : Volume, itk.Image or [z, y, x] array (``spacing=``, ``origin=``, ``direction=`` accepted)
    points : array-like (n, 3) of physical (x, y, z) mm
    sigma : Gaussian scale of the derivatives, mm, > 0 (default 2.0)
    iso : iso-value, used with ``project`` (default -650 HU)
    interpolation : ``"linear"`` (the paper) or ``"cubic"``
    project : move each point onto the iso-surface first (4.2.2) and report the projected point
    search : with ``project``, how far to search for the surface, mm (default 3 voxel diagonals)

    Returns
    -------
    dict of NumPy arrays: ``points`` (n, 3), ``k1``, ``k2`` (n,) in 1/mm, ``e1``, ``e2``, ``normal`` (n, 3),
    ``status`` (n,) of ``"ok"``, ``"outside"``, ``"flat"``, ``"umbilic"``, ``"no-surface"``, and
    ``status_code`` (n,) indexing :data:`STATUS_NAMES`.  Points without an answer (outside, flat) get zeros.
    """
    v = as_volume(volume, **geometry)
    pts = _np.asarray(points, dtype=float)
    if pts.ndim == 1 and pts.size == 3:
        pts = pts.reshape(1, 3)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ValueError("points: expected an array of shape (n, 3) of physical (x, y, z) mm, got shape %s" % (pts.shape,))
    if search is not None and not (float(search) > 0.0):
        raise ValueError("search: expected a distance > 0 mm")
    out = _core.curvature(
        *v._core_args(), _np.ascontiguousarray(pts), float(sigma), float(iso), interpolation, bool(project),
        0.0 if search is None else float(search)
    )
    out["status"] = _np.array(STATUS_NAMES, dtype=object)[out["status_code"]].astype(str)
    return out


def curvature_image(volume, sigma=2.0, narrow_band=False, iso=-650.0, band_radius=1, directions=True, normals=False, **geometry):
    """Principal curvatures and directions at every voxel (``PrincipalCurvatureImageFilter``, paper 4.2.1).

    Parameters
    ----------
    volume : Volume, itk.Image or [z, y, x] array
    sigma : Gaussian scale, mm, > 0 (default 2.0)
    narrow_band : compute only within ``band_radius`` voxels (0..16, default 1) of a crossing of ``iso``
        (default -650 HU) between face neighbours; other voxels get zeros and status ``"outside"``
        (default False: the whole volume, through ITK's recursive Gaussian filters)
    directions : also return e1, e2 (default True);  normals : also return N (default False)

    Returns
    -------
    dict: ``k1``, ``k2`` [z, y, x] float32 in 1/mm; ``e1``, ``e2`` (and ``normal``) [z, y, x, 3] float32
    (x, y, z components, LPS); ``status_code`` [z, y, x] uint8 indexing :data:`STATUS_NAMES`;
    ``computed_voxels``.
    """
    if not 0 <= int(band_radius) <= 16:
        raise ValueError("band_radius: expected 0..16 voxels, got %r" % (band_radius,))
    v = as_volume(volume, **geometry)
    return _core.curvature_image(
        *v._core_args(), float(sigma), bool(narrow_band), float(iso), int(band_radius), bool(directions), bool(normals)
    )


class StreamlineList(list):
    """A list of streamline dicts plus ``summaries``: per traced family (``"max"``, ``"min"``) a dict with
    ``seeds_tried``, ``seeds_rejected``, ``seeds_degenerate``, ``reached_maximum_streamlines``,
    ``empty_reason`` (why no line was traced, else empty) and ``stops`` (count per stop reason)."""

    summaries = {}


def streamlines(
    volume,
    center,
    radius=16.0,
    sigma=2.0,
    iso=-650.0,
    family="both",
    integrator="euler",
    interpolation="linear",
    seeding="curvature",
    even_spacing=2.0,
    maximum_streamlines=1000,
    termination="paper",
    closure_distance=1.0,
    closure_arc_length=5.0,
    maximum_steps=2000,
    **geometry
):
    """Lines of curvature on the iso-surface in a patch about ``center`` (paper 4.2.2-4.2.3), seeded and
    spaced by curvature (or evenly).  The same computation as ``polyp-cad streamlines``.

    Parameters
    ----------
    volume : Volume, itk.Image or [z, y, x] array
    center : (x, y, z) mm, the patch centre; projected onto the surface it is the first seed
    radius : patch radius, mm, > 0 (default 16)
    sigma : Gaussian scale, mm (default 2.0);  iso : iso-value (default -650 HU)
    family : ``"max"`` (along e1), ``"min"`` (along e2) or ``"both"``
    integrator : ``"euler"`` (the paper), ``"rk2"``, ``"rk4"``;  interpolation : ``"linear"`` or ``"cubic"``
    seeding : ``"curvature"`` (the paper's d_s / d_v) or ``"even"`` (``even_spacing`` mm apart)
    maximum_streamlines : bound per family (default 1000);  maximum_steps : bound per half-line (default 2000)
    termination : ``"paper"`` (a line goes on past its own earlier points and ends where it retraces itself)
        or ``"closure"`` (a line ends where it first comes back near itself)
    closure_distance, closure_arc_length : a line is closed when two of its points lie closer than
        ``closure_distance`` mm with at least ``closure_arc_length`` mm of line between them (paper 5.2)

    Returns
    -------
    :class:`StreamlineList` of dicts, in the order the tracer made them: ``points`` (n, 3) mm,
    ``normals`` (n, 3), ``k1``, ``k2`` (n,) 1/mm, ``family`` (``"max"``/``"min"``), ``closed`` (bool),
    ``loop`` (bool: closed with its ends within the closure distance), ``closure_gap`` (mm, -1 when open), ``length`` (mm), ``seed`` and ``seed_index``, ``backward_stop`` and
    ``forward_stop`` (why each end ended: ``"left-patch"``, ``"too-close"``, ``"closed"``, ...).  A centre
    far from any surface gives an empty list whose ``summaries`` say why.
    """
    if int(maximum_streamlines) < 1:
        raise ValueError("maximum_streamlines: expected at least 1, got %r" % (maximum_streamlines,))
    if int(maximum_steps) < 1:
        raise ValueError("maximum_steps: expected at least 1, got %r" % (maximum_steps,))
    v = as_volume(volume, **geometry)
    out = _core.streamlines(
        *v._core_args(),
        list(_triple(center, "center")),
        float(radius),
        float(sigma),
        float(iso),
        family,
        integrator,
        interpolation,
        seeding,
        float(even_spacing),
        int(maximum_streamlines),
        termination,
        float(closure_distance),
        float(closure_arc_length),
        int(maximum_steps),
    )
    lines = StreamlineList(out["lines"])
    lines.summaries = out["summaries"]
    return lines


def candidate_features(
    lines,
    center,
    family="max",
    number_selected=3,
    minimum_hyperbolic_percentage=50.0,
    closure_distance=1.0,
    closure_arc_length=5.0,
    hyperbolic_tolerance=0.01,
):
    """Features of the lines of curvature about one candidate (paper 5): selection of the
    ``number_selected`` lines of ``family`` with the most hyperbolic points (each with at least
    ``minimum_hyperbolic_percentage`` %; a point is hyperbolic when k1 > ``hyperbolic_tolerance`` and
    k2 < -``hyperbolic_tolerance``, 1/mm, default 0.01; 0 is the paper's sign test), their winding angle, closure and mean radius.  The winding angle sums
    the turns along the points as traced; a line's closing segment (last point to first) is added only when the
    line is closed and its ends lie closer than ``closure_distance``.

    ``lines`` are streamline dicts (as :func:`streamlines` returns them; ``points``, ``k1``, ``k2`` and
    ``family`` are required).  Returns a dict: every name of :data:`FEATURE_NAMES` (``winding_angle`` in
    rad, ``mean_radius_mm``, ``hyperbolic_percentage``, ...; pre-detection figures are 0 here), plus
    ``closed`` (bool), ``best_streamline`` (index into ``lines``, -1 when none is selected), ``selected``
    (indices) and ``arc_length_mm``."""
    if int(number_selected) < 1:
        raise ValueError("number_selected: expected 1..1000, got %r" % (number_selected,))
    return _core.candidate_features(
        list(lines),
        list(_triple(center, "center")),
        family,
        int(number_selected),
        float(minimum_hyperbolic_percentage),
        float(closure_distance),
        float(closure_arc_length),
        float(hyperbolic_tolerance),
    )


def _volume_from_core(d):
    v = Volume(d["array"], d["spacing"], d["origin"], d["direction"])
    v.log = d.get("log", "")
    return v


def phantom(
    seed=1,
    size=(320, 320, 200),
    spacing=(0.77, 0.77, 1.6),
    polyps=8,
    noise=20.0,
    stool_balls=4,
    bumps=3,
    rectal_tube=True,
    minimum_diameter=3.0,
    maximum_diameter=15.0,
    fluid_depth=0.0,
    randomize=False,
    stratum="standard",
    max_voxels=30.0,
):
    """A synthetic CT colonography scan with known polyps (``ColonPhantomImageSource``).

    ``size`` in voxels and ``spacing`` in mm are (x, y, z); the returned array is [z, y, x].  The same
    seed gives the same volume.  Returns ``(volume, truth)``: a :class:`Volume` in HU and the truth dict
    (polyps with centre, diameter, shape; mimics; folds) as ``polyp-cad phantom`` writes truth.json.

    ``randomize=True`` draws the scan from the randomized family instead: every condition (grid and its
    direction cosines, patient position, blur, noise, anatomy, lesions, mimics) comes from ``seed`` within
    the ranges of ``stratum`` (a name of :func:`phantom_strata`, or ``"any"``), at most ``max_voxels``
    million voxels; the other arguments are not used.  The same as ``polyp-cad phantom --randomize
    --stratum S --seed N``; ``truth["conditions"]`` lists what was drawn."""
    if int(seed) < 0 or min(int(polyps), int(stool_balls), int(bumps)) < 0:
        raise ValueError("phantom: seed and counts must be >= 0")
    d = _core.phantom(
        int(seed),
        [float(n) for n in _triple(size, "size")],
        list(_triple(spacing, "spacing")),
        int(polyps),
        float(noise),
        int(stool_balls),
        int(bumps),
        bool(rectal_tube),
        float(minimum_diameter),
        float(maximum_diameter),
        float(fluid_depth),
        bool(randomize),
        str(stratum),
        float(max_voxels),
    )
    return _volume_from_core(d), _json.loads(d["truth"])


def phantom_strata():
    """The strata of the randomized phantom family: a list of ``(name, description)``."""
    return list(_core.phantom_strata())


def read_volume(path, series=""):
    """Reads a volume file ITK reads (.nrrd, .mha, .nii, ...) or a DICOM folder (the CT series with the most
    slices, or ``series``) as a :class:`Volume` in HU; ``volume.log`` lists the decisions taken."""
    return _volume_from_core(_core.read_volume(_os.fsdecode(path), str(series)))


def write_volume(volume, path, **geometry):
    """Writes a volume (float) to a file ITK writes (.nrrd, .mha, .nii, ...)."""
    v = as_volume(volume, **geometry)
    _core.write_volume(*v._core_args(), _os.fsdecode(path))


def detect(
    source,
    scoring="logistic",
    threshold=None,
    operating_point=None,
    sigma=2.0,
    iso=-650.0,
    interpolation="linear",
    integrator="euler",
    termination="paper",
    hyperbolic_tolerance=0.01,
    threads=0,
    model=None,
    series="",
    streamlines=False,
    cleansing="auto",
    **geometry
):
    """The whole CAD run of ``polyp-cad detect`` (paper 6.1): lumen, candidates, lines of curvature,
    features, score, marks.

    ``source`` is a DICOM folder or volume file (``str`` or path-like), or a volume (Volume, itk.Image,
    array with geometry).  ``scoring`` ``"logistic"`` (built-in model, or ``model``: a JSON file) or
    ``"paper"`` (the paper's winding angle and mean radius; ``"features"`` is the same); ``threshold`` the mark
    threshold (probability, or winding angle in rad), or ``operating_point`` ``"fp=N"`` (the model's calibrated
    threshold for N false marks per scan) or ``"threshold=T"``; by default the model's own operating point (the
    paper's scoring: 5.0 rad).  ``termination`` ``"paper"`` or
    ``"closure"`` as for :func:`streamlines`; ``hyperbolic_tolerance`` as for :func:`candidate_features`.
    ``threads`` 0 uses all cores; the
    result does not depend on it.  ``cleansing`` ``"auto"`` (electronic cleansing of tagged fluid and stool touching
    the lumen, when there is any), ``"off"`` or ``"on"``, as ``detect --cleansing``.

    Returns a dict: ``marks`` (list of ``id``, ``position`` (x, y, z) mm, ``diameter_mm``, ``score``),
    ``candidates`` (``id``, ``position``, ``voxels``, ``volume_mm3``, ``extent_mm``, ``features`` dict,
    ``score``, ``mark``, and with ``streamlines=True`` their lines), ``lumen_voxels``, ``lumen_channel_cuts``
    (where the lumen was cut from air reaching outside the body, a rectal catheter's open channel: ``centre_mm``
    (x, y, z), ``area_mm2``), ``cleansing`` (``mode``, ``ran``, ``cleansed_volume_ml``, ``cleansed_voxels``,
    ``blur_sigma_mm``), ``seconds`` per stage,
    the DICOM ``patient_id``, ``study_instance_uid``, ``series_instance_uid``, ``scoring``, ``source``."""
    t = float("nan") if threshold is None else float(threshold)
    model_text = ""
    if model is not None:
        with open(model, "r", encoding="utf-8") as f:
            model_text = f.read()
    if threads is None or int(threads) < 0:
        raise ValueError("threads: expected 0 (all cores) or a positive number")
    # The settings by the names polyp-cad detect gives them (the compiled module's PolypCadRequest).
    options = {
        "scoring": str(scoring),
        "threshold": t,
        "operating_point": "" if operating_point is None else str(operating_point),
        "sigma": float(sigma),
        "iso": float(iso),
        "interpolation": str(interpolation),
        "integrator": str(integrator),
        "termination": str(termination),
        "hyperbolic_tolerance": float(hyperbolic_tolerance),
        "threads": int(threads),
        "model": model_text,
        "streamlines": bool(streamlines),
        "cleansing": str(cleansing),
    }
    if isinstance(source, (str, bytes)) or hasattr(source, "__fspath__"):
        return _core.detect_path(_os.fsdecode(source), str(series), options)
    v = as_volume(source, **geometry)
    return _core.detect_array(*v._core_args(), options)
