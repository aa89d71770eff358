"""poise.assess on several threads: chunks with exact seams give the serial run's
verdicts bit for bit, including when a chunk's warm-up cannot see the state it needs
and the chunk is re-run from the true one (crates/py/src/chunked.rs)."""
from __future__ import annotations

import numpy as np
import pytest

import poise
from poise import _poise


def walk(n, contacts=None, sway=0.0):
    """n samples of the eq. 5-7 walk at 100 Hz; feet y swaying by `sway` (m) so the
    measured step width changes from one double support to the next."""
    t = np.arange(n) * 0.01
    g = poise.gait_trajectory(t)
    left = np.c_[g["left"], np.zeros(n)]
    right = np.c_[g["right"], np.zeros(n)]
    left[:, 1] += sway * np.sin(0.37 * t)
    right[:, 1] -= sway * np.cos(0.23 * t)
    h = poise.default_settings("gait")["leg_length"]
    kw = dict(subject={"leg_length_left": h, "leg_length_right": h})
    if contacts == "stance":
        st = g["stance"]
        # Single support from the generator's stance, double support on every 40th sample.
        ds = (np.arange(n) % 40) == 0
        kw["left_contact"] = np.where((st == 0) | ds, 2, 1)
        kw["right_contact"] = np.where((st == 1) | ds, 2, 1)
    return t, g["com"], left, right, g["com_velocity"], kw


def assert_identical(a, b):
    """Every column equal bit for bit (NaN = NaN, -0.0 != 0.0).

    If the SFPE gains a warm-start hint (answers depending on history at solver tolerance,
    ~1e-12), a chunk starts from a different hint than the serial run had and identity
    becomes agreement: replace the byte comparison of float columns below by
    ``np.testing.assert_allclose(x, y, rtol=0, atol=1e-10)`` and keep the rest exact.
    """
    keys = [k for k in a if not k.startswith("_")]
    assert keys == [k for k in b if not k.startswith("_")]
    for k in keys:
        x, y = a[k], b[k]
        if isinstance(x, list):
            assert x == y, k
            continue
        x, y = np.asarray(x), np.asarray(y)
        assert x.dtype == y.dtype and x.shape == y.shape, k
        if x.dtype == object:
            assert np.array_equal(x, y), k
        else:
            assert x.tobytes() == y.tobytes(), f"{k}: first difference at row " \
                f"{np.flatnonzero(np.any((x != y).reshape(len(x), -1), axis=1))[:1]}"


@pytest.mark.parametrize("velocity", [True, False], ids=["velocity", "differentiated"])
@pytest.mark.parametrize("contacts", [None, "stance"])
def test_many_chunks_equal_the_serial_run_on_a_long_walk(velocity, contacts):
    n = 120_000
    t, com, left, right, vel, kw = walk(n, contacts, sway=0.03)
    if velocity:
        kw["com_velocity"] = vel
    serial = _poise.assess(t, com, left, right, threads=1, **kw)
    assert list(serial["_bounds"]) == [0, n] and len(serial["_rerun"]) == 0
    par = _poise.assess(t, com, left, right, threads=3, min_chunk=7_000, **kw)
    assert len(par["_bounds"]) == 13  # 12 chunks: min(120000 // 7000, 3 threads * 4)
    # The warm-up (2048 samples) saw the state every chunk needs: no re-run.
    assert not par["_rerun"].any()
    assert_identical(serial, par)
    # The walk exercises the engine: XCoM outside the BoS, step advice, single supports.
    classes = set(poise.CLASSES[c] for c in np.unique(serial["class"]))
    assert {"stable", "step_required"} <= classes or {"marginal", "step_required"} <= classes
    if contacts:
        assert np.unique(serial["swing_landing"][:, 1][np.isfinite(serial["swing_landing"][:, 1])]).size > 100


def test_the_public_call_splits_long_runs_and_matches_threads_1():
    n = 100_000  # >= 2 * 20000: chunked with the default floor
    t, com, left, right, vel, kw = walk(n, "stance", sway=0.03)
    one = poise.assess(t, com, left, right, com_velocity=vel, threads=1, **kw)
    two = poise.assess(t, com, left, right, com_velocity=vel, threads=2, **kw)
    every = poise.assess(t, com, left, right, com_velocity=vel, **kw)
    assert "_bounds" not in two and "_rerun" not in two
    assert_identical(one, two)
    assert_identical(one, every)
    raw = _poise.assess(t, com, left, right, com_velocity=vel, threads=2, **kw)
    assert len(raw["_bounds"]) == 6  # 5 chunks of 20000


def test_a_seam_the_warm_up_cannot_see_is_re_run_and_still_matches():
    # Double support only in the first 20 samples, with a 0.30 m step width; single
    # support after that. A chunk's warm-up (the 500 samples before it) never sees a
    # double support, so it starts with the default width (0.10 m) instead of the
    # 0.30 m the serial run carries: the seam check must fail and the chunk be re-run.
    n = 60_000
    t, com, left, right, vel, kw = walk(n)
    left[:20, 1], right[:20, 1] = 0.15, -0.15
    st = poise.gait_trajectory(t)["stance"]
    lc = np.where(st == 0, 2, 1)
    rc = np.where(st == 1, 2, 1)
    lc[:20] = rc[:20] = 2
    kw.update(com_velocity=vel, left_contact=lc, right_contact=rc)
    serial = _poise.assess(t, com, left, right, threads=1, **kw)
    par = _poise.assess(t, com, left, right, threads=2, min_chunk=10_000, warmup=500, **kw)
    bounds = par["_bounds"]
    assert len(bounds) == 7
    assert par["_rerun"].all(), par["_rerun"]  # every seam fell back
    assert_identical(serial, par)
    # The fallback matters: a chunk started from the warm-up state alone (a fresh
    # assessor over the same warm-up and chunk) lands the swing foot elsewhere.
    b0, b1 = bounds[1] - 500, bounds[2]
    naive = _poise.assess(t[b0:b1], com[b0:b1], left[b0:b1], right[b0:b1], threads=1,
                          **{k: (v[b0:b1] if isinstance(v, np.ndarray) else v) for k, v in kw.items()})
    lateral = naive["swing_landing"][500:, 1] - serial["swing_landing"][bounds[1]:b1, 1]
    assert np.nanmax(np.abs(lateral)) == pytest.approx(0.20, abs=1e-9)  # 0.30 - 0.10 m


def test_threads_argument():
    t, com, left, right, vel, kw = walk(1000)
    with pytest.raises(poise.InputError, match="threads: must be at least 1"):
        poise.assess(t, com, left, right, threads=0)
    with pytest.raises(poise.InputError, match="min_chunk"):
        _poise.assess(t, com, left, right, min_chunk=0)
    # Short runs stay serial whatever threads says.
    raw = _poise.assess(t, com, left, right, threads=8)
    assert list(raw["_bounds"]) == [0, 1000]
    assert_identical(raw, _poise.assess(t, com, left, right, threads=1))


def test_assess_markers_in_chunks_equals_serial(trial):
    rec = poise.import_c3d(trial)
    args = (rec["labels"], rec["markers"], rec["rate"])
    kw = dict(t0=rec["t"][0], subject={"mass": rec["subject"]["mass"], "height": rec["subject"]["height"]})
    serial = _poise.assess_markers(*args, threads=1, **kw)
    # Small chunks and a short warm-up so the seams are real ones on this short trial.
    par = _poise.assess_markers(*args, threads=2, min_chunk=15, warmup=10, **kw)
    assert len(par["verdicts"]["_bounds"]) == 9  # 8 chunks: min(samples // 15, 2 * 4)
    assert_identical(serial["verdicts"], par["verdicts"])
    for k in ("events", "steps"):
        assert_identical(serial[k], par[k])
    public = poise.assess_markers(*args, threads=2, **kw)
    assert "_bounds" not in public["verdicts"]
