"""The wheel's verdicts on the shipped example equal the CLI's (`poise assess --csv`),
field by field, to 1e-12."""
from __future__ import annotations

import csv
import math
import os
import shutil
import subprocess

import numpy as np
import pytest

import poise

from conftest import ROOT

EXAMPLES = sorted((ROOT / "examples").glob("*.mcap"))

# CSV column -> (verdict key, column index or None).
NUMERIC = {
    "t": ("t", None),
    "com_x": ("com", 0), "com_y": ("com", 1), "com_z": ("com", 2),
    "xcom_x": ("xcom", 0), "xcom_y": ("xcom", 1),
    "com_margin": ("com_margin", None), "xcom_margin": ("xcom_margin", None),
    "capture_margin": ("capture_margin", None),
    "zmp_x": ("zmp", 0), "zmp_y": ("zmp", 1), "zmp_margin": ("zmp_margin", None),
    "cop_x": ("cop", 0), "cop_y": ("cop", 1), "cop_margin": ("cop_margin", None),
    "mos_ml_left": ("mos_ml", 0), "mos_ml_right": ("mos_ml", 1),
    "step_length_required": ("step_length_required", None),
    "landing_margin": ("landing_margin", None),
    "potential_energy": ("potential_energy", None),
}


def cli_csv(mcap, out):
    """The CLI's CSV: $POISE_CLI if set, else `cargo run --release -p poise-cli`."""
    exe = os.environ.get("POISE_CLI")
    if exe:
        cmd = [exe]
    elif shutil.which("cargo"):
        cmd = ["cargo", "run", "--quiet", "--release", "-p", "poise-cli", "--"]
    else:
        pytest.skip("SKIPPED: neither $POISE_CLI nor cargo is available to run the CLI")
    cmd += ["assess", str(mcap), "--csv", str(out), "--quiet"]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=1800)
    assert out.exists(), f"the CLI's assess wrote no CSV (exit {r.returncode}): {r.stderr[-400:]}"
    with open(out, newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.mark.skipif(not EXAMPLES, reason="SKIPPED: no examples/*.mcap in the repository")
@pytest.mark.parametrize("mcap", EXAMPLES, ids=lambda p: p.name)
def test_wheel_verdicts_equal_the_cli(mcap, tmp_path):
    rows = cli_csv(mcap, tmp_path / "cli.csv")
    v = poise.assess_mcap(mcap)["verdicts"]
    assert len(rows) == len(v["t"]) > 0
    np.testing.assert_array_equal([int(r["log_time_ns"]) for r in rows], v["log_time_ns"])
    for key in ("class", "reason", "phase"):
        assert [r[key] for r in rows] == list(v[key]), key
    worst = 0.0
    for col, (key, j) in NUMERIC.items():
        want = np.array([float(r[col]) if r[col] not in ("", "nan", "NaN") else math.nan for r in rows])
        got = np.asarray(v[key], dtype=float)
        got = got if j is None else got[:, j]
        same_nan = np.isnan(want) == np.isnan(got)
        assert same_nan.all(), f"{col}: NaN in one and not the other at {np.flatnonzero(~same_nan)[:5]}"
        ok = ~np.isnan(want)
        if ok.any():
            d = float(np.max(np.abs(want[ok] - got[ok])))
            worst = max(worst, d)
            assert d <= 1e-12, f"{col}: max difference {d:e}"
    print(f"{mcap.name}: {len(rows)} verdicts, worst field difference {worst:e}")


def cli_run(args):
    exe = os.environ.get("POISE_CLI")
    if exe:
        cmd = [exe]
    elif shutil.which("cargo"):
        cmd = ["cargo", "run", "--quiet", "--release", "-p", "poise-cli", "--"]
    else:
        pytest.skip("SKIPPED: neither $POISE_CLI nor cargo is available to run the CLI")
    r = subprocess.run(cmd + args, cwd=ROOT, capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, r.stderr[-400:]


@pytest.mark.skipif(not EXAMPLES, reason="SKIPPED: no examples/*.mcap in the repository")
@pytest.mark.parametrize("encoding", ["cdr", "json"])
def test_read_mcap_decodes_the_cli_verdicts_in_either_encoding(encoding, tmp_path):
    mcap = EXAMPLES[0]
    out = tmp_path / f"verdicts-{encoding}.mcap"
    cli_run(["assess", str(mcap), "-o", str(out), "--verdict-encoding", encoding, "--quiet"])
    topics = poise.read_mcap(out)["topics"]
    assert "/poise/verdict" in topics, sorted(topics)
    got = topics["/poise/verdict"]
    want = poise.assess_mcap(mcap)["verdicts"]
    for key in ("xcom_margin", "com_margin", "potential_energy"):
        a = np.array([math.nan if x is None else x for x in got[key]], dtype=float)
        b = np.asarray(want[key], dtype=float)
        assert a.shape == b.shape, key
        assert (np.isnan(a) == np.isnan(b)).all(), key
        ok = ~np.isnan(b)
        assert np.max(np.abs(a[ok] - b[ok])) <= 1e-12, key
