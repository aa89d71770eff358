"""C3D import, MCAP write/read round trip (checked with the independent `mcap` reader),
and unreadable files."""
from __future__ import annotations

import json

import numpy as np
import pytest

import poise


def test_import_c3d_is_in_metres_and_task_space(trial):
    rec = poise.import_c3d(trial)
    f, m, _ = rec["markers"].shape
    assert m == len(rec["labels"]) and f == len(rec["t"]) and rec["rate"] == pytest.approx(100.0)
    pelvis = [i for i, l in enumerate(rec["labels"]) if "IAS" in l or "IPS" in l]
    z = rec["markers"][:, pelvis, 2]
    assert 0.7 < np.nanmean(z) < 1.2  # pelvis height in metres, z up
    assert rec["subject"]["mass"] > 40


def test_mcap_round_trip_and_independent_reader(trial, tmp_path):
    rec = poise.import_c3d(trial)
    out = tmp_path / "trial.mcap"
    n = poise.write_mcap(out, rec)
    assert n == rec["markers"].shape[0]
    back = poise.read_mcap(out)
    assert back["end"] == "complete" and back["labels"] == rec["labels"]
    np.testing.assert_allclose(back["markers"], rec["markers"], atol=1e-12, equal_nan=True)
    np.testing.assert_allclose(back["t"], rec["t"], atol=1e-9)
    assert len(back["events"]["t"]) == len(rec["events"]["t"])
    # The python `mcap` package (not ours) reads the same frames.
    mcap_reader = pytest.importorskip("mcap.reader")
    with open(out, "rb") as fh:
        msgs = [(s.name, json.loads(m.data)) for s, c, m in mcap_reader.make_reader(fh).iter_messages()]
    frames = [d for name, d in msgs if name == "poise.MarkerFrame"]
    assert len(frames) == n
    p = frames[0]["markers"][0]["position"]
    np.testing.assert_allclose([p["x"], p["y"], p["z"]], rec["markers"][0, 0], atol=1e-12)


def test_assess_mcap_equals_assess_markers(trial, tmp_path):
    rec = poise.import_c3d(trial)
    out = tmp_path / "trial.mcap"
    poise.write_mcap(out, rec)
    a = poise.assess_mcap(out)
    back = poise.read_mcap(out)
    s = back["subject"] or {}
    b = poise.assess_markers(back["labels"], back["markers"], back["rate"], t0=back["t"][0],
                             subject={k: s[k] for k in ("mass", "height") if s.get(k)} or None)
    assert len(a["verdicts"]["t"]) == len(b["verdicts"]["t"])
    np.testing.assert_array_equal(a["verdicts"]["class"], b["verdicts"]["class"])


def test_unreadable_files_raise_file_error(tmp_path):
    with pytest.raises(poise.FileError, match="nope.c3d"):
        poise.import_c3d(tmp_path / "nope.c3d")
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"this is not an mcap file at all" * 10)
    with pytest.raises(poise.FileError, match="junk.mcap"):
        poise.read_mcap(junk)
    with pytest.raises(poise.FileError, match="junk.mcap"):
        poise.assess_mcap(junk)
    bad = tmp_path / "bad.c3d"
    bad.write_bytes(b"\x00" * 600)
    with pytest.raises(poise.FileError, match="bad.c3d"):
        poise.import_c3d(bad)
    assert issubclass(poise.FileError, poise.PoiseError)


def test_truncated_mcap_is_read_up_to_the_cut(trial, tmp_path):
    rec = poise.import_c3d(trial)
    out = tmp_path / "t.mcap"
    poise.write_mcap(out, rec, compression="none")
    data = out.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[:-50])  # footer gone: every chunk still readable
    r = poise.read_mcap(cut)
    assert r["end"].startswith("truncated") and len(r["t"]) == len(rec["t"])
    cut.write_bytes(data[: len(data) // 2])  # inside the (only) chunk: nothing whole left
    try:
        r = poise.read_mcap(cut)
    except poise.FileError as e:
        assert "truncated" in str(e)
    else:
        assert r["end"].startswith("truncated") and len(r["t"]) < len(rec["t"])
