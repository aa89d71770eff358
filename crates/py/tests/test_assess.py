"""The Assessor over arrays and over whole marker recordings, gait events, DataFrames,
and bad input."""
from __future__ import annotations

import numpy as np
import pytest

import poise

G = 9.80665


def standing(n=100, rate=100.0):
    t = np.arange(n) / rate
    com = np.tile([0.0, 0.0, 0.95], (n, 1))
    left = np.tile([0.0, 0.1, 0.0], (n, 1))
    right = np.tile([0.0, -0.1, 0.0], (n, 1))
    return t, com, left, right


def test_quiet_standing_is_stable_and_matches_saddle_space():
    t, com, left, right = standing()
    v = poise.assess(t, com, left, right, com_velocity=np.zeros_like(com),
                     left_contact=np.ones(len(t), bool), right_contact=np.ones(len(t), bool))
    assert (v["class"] == "stable").all() and (v["phase"] == "double").all()
    assert v["xcom"].shape == (100, 2) and v["mos_ml"].shape == (100, 2)
    # Hof 2007 MoS ML: s (y_CoP - y_XCoM), s = +1 left, -1 right: 0.1 m each here.
    np.testing.assert_allclose(v["mos_ml"], 0.1, atol=1e-12)
    # The verdict's saddle numbers are poise-saddle's (same core function).
    s = poise.saddle_evaluate(left[:, :2], right[:, :2], 0.53 * 1.70, 0.53 * 1.70, com,
                              np.zeros_like(com), 70.0, errors="nan")
    np.testing.assert_allclose(v["saddle_point"], s["saddle_point"], atol=1e-12)


def test_moving_com_gives_xcom_of_hof():
    n = 50
    t, com, left, right = standing(n)
    vel = np.tile([0.4, 0.05, 0.0], (n, 1))
    com[:, 0] = 0.4 * t
    v = poise.assess(t, com, left, right, com_velocity=vel)
    w0 = v["omega0"]
    assert np.all(np.isfinite(w0))
    np.testing.assert_allclose(v["xcom"], com[:, :2] + vel[:, :2] / w0[:, None], atol=1e-12)


def test_nan_sample_is_an_invalid_verdict_with_its_reason():
    t, com, left, right = standing(10)
    com[3, 2] = np.nan
    v = poise.assess(t, com, left, right, com_velocity=np.zeros_like(com))
    assert v["class"][3] == "invalid_input"
    assert v["reason"][3].startswith("not_finite")
    assert (np.delete(v["class"], 3) != "invalid_input").all()


def test_wrong_shapes_raise_input_error():
    t, com, left, right = standing(10)
    with pytest.raises(poise.InputError, match=r"left_cop: expected shape \(N, 3\), got \(10, 2\)"):
        poise.assess(t, com, left[:, :2], right)
    with pytest.raises(poise.InputError, match="t: expected 10 values"):
        poise.assess(t[:5], com, left, right)
    with pytest.raises(poise.InputError, match="contact code"):
        poise.assess(t, com, left, right, left_contact=np.full(10, 9))
    with pytest.raises(poise.SettingsError, match="marginal_treshold.*unknown"):
        poise.assess(t, com, left, right, settings={"marginal_treshold": 0.1})
    with pytest.raises(poise.SettingsError, match="mass"):
        poise.assess(t, com, left, right, subject={"mass": -3})


def test_whole_recording_from_markers(trial):
    rec = poise.import_c3d(trial)
    frames = rec["markers"].shape[0]
    r = poise.assess_markers(rec["labels"], rec["markers"], rec["rate"], t0=rec["t"][0],
                             subject={"mass": rec["subject"]["mass"], "height": rec["subject"]["height"]})
    v = r["verdicts"]
    assert len(v["t"]) == frames  # one verdict per frame
    np.testing.assert_allclose(v["t"], rec["t"], atol=1e-9)
    valid = v["class"] != "invalid_input"
    assert valid.mean() > 0.8
    assert set(np.unique(v["class"])) <= set(poise.CLASSES)
    # Gait events of a walking trial: heel strikes on both sides.
    e = r["events"]
    assert len(e["t"]) >= 2 and set(e["side"]) <= {"left", "right"}
    assert set(e["kind"]) <= set(poise.EVENT_KINDS)


def test_missing_markers_raise(trial):
    rec = poise.import_c3d(trial)
    keep = [i for i, l in enumerate(rec["labels"]) if "FCC" not in l and "HEE" not in l]
    with pytest.raises(poise.MissingMarkerError, match="heel"):
        poise.assess_markers([rec["labels"][i] for i in keep], rec["markers"][:, keep], rec["rate"])
    with pytest.raises(poise.InputError, match="markers per frame"):
        poise.assess_markers(rec["labels"][:3], rec["markers"], rec["rate"])
    with pytest.raises(poise.InputError, match="unknown preset"):
        poise.assess_markers(rec["labels"], rec["markers"], rec["rate"], preset="vicon9")


def test_dataframe(trial):
    pd = pytest.importorskip("pandas")
    rec = poise.import_c3d(trial)
    r = poise.assess_markers(rec["labels"], rec["markers"], rec["rate"])
    df = poise.to_dataframe(r["verdicts"])
    assert isinstance(df, pd.DataFrame) and len(df) == rec["markers"].shape[0]
    for c in ("xcom_x", "xcom_y", "mos_ml_left", "mos_ml_right", "xcom_margin", "class"):
        assert c in df.columns
    assert df["class"].dtype.name == "category"


def test_dataframe_has_the_values_and_does_not_alias_the_result():
    t, com, left, right = standing(50)
    v = poise.assess(t, com, left, right, com_velocity=np.zeros_like(com))
    df = poise.to_dataframe(v)
    np.testing.assert_array_equal(df["xcom_margin"].to_numpy(), v["xcom_margin"])
    np.testing.assert_array_equal(df["mos_ml_left"].to_numpy(), v["mos_ml"][:, 0])
    before = v["xcom_margin"].copy()
    df.loc[df.index[0], "xcom_margin"] = 123.0  # a write to the frame ...
    df.loc[df.index[1], "mos_ml_left"] = 123.0
    np.testing.assert_array_equal(v["xcom_margin"], before)  # ... leaves the result alone
    assert v["mos_ml"][1, 0] != 123.0
