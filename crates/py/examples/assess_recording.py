"""Assess a real gait recording with poise and save a figure.

    python crates/py/examples/assess_recording.py [RECORDING.c3d|.mcap] [OUT.png]

Default recording: gaitalytics' treadmill_events.c3d (else the first Schreiber & Moissenet
2019 trial) in ../shared/data/ (relative to the repository root); default figure: crates/py/examples/out/assess_recording.png.
"""
from __future__ import annotations

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import poise  # noqa: E402
import poise.dask  # noqa: E402  (assess_file: C3D or MCAP, subject from the file)

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[2]
COLORS = {
    "stable": "tab:green",
    "marginal": "tab:olive",
    "step_required": "tab:orange",
    "unrecoverable": "tab:red",
    "invalid_input": "tab:gray",
}


def main() -> int:
    if len(sys.argv) > 1:
        path = pathlib.Path(sys.argv[1])
    else:
        data = ROOT.parent / "shared" / "data"
        trials = [p for p in [data / "gaitalytics" / "treadmill_events.c3d"] if p.exists()]
        trials += sorted((data / "schreiber_moissenet_2019").glob("*_C4_*.c3d"))
        if not trials:
            print("SKIPPED: no recording given and none under ../shared/data/")
            return 0
        path = trials[0]
    out = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else HERE / "out" / "assess_recording.png"
    out.parent.mkdir(parents=True, exist_ok=True)

    r = poise.dask.assess_file(str(path))
    v, ev = r["verdicts"], r["events"]
    t = v["t"]
    classes, counts = np.unique(v["class"], return_counts=True)
    print(f"{path.name}: {len(t)} samples, " + ", ".join(f"{c} {n}" for c, n in zip(classes, counts)))

    fig, (ax0, ax1, ax2) = plt.subplots(3, 1, figsize=(10, 11), gridspec_kw={"height_ratios": [1.3, 1, 1]})
    fig.suptitle(f"poise {poise.__version__}: {path.name}")

    # Ground plane: saddle points, CoM-derived XCoM coloured by verdict class.
    ok = v["class"] != "invalid_input"
    ax0.plot(v["saddle_point"][ok, 0], v["saddle_point"][ok, 1], "k-", lw=0.8, label="saddle point s0")
    for c, col in COLORS.items():
        m = v["class"] == c
        if m.any():
            ax0.scatter(v["xcom"][m, 0], v["xcom"][m, 1], s=8, color=col, label=f"XCoM ({c})")
    ax0.set_xlabel("x forward (m)")
    ax0.set_ylabel("y left (m)")
    ax0.set_aspect("equal", adjustable="datalim")
    ax0.legend(loc="upper left", fontsize=8, ncol=2)
    ax0.set_title("XCoM over the ground (Hof 2005) and the saddle point (Tiseo 2018 eq. A.5)")

    ax1.plot(t, v["xcom_margin"], label="XCoM margin to BoS (eq. 9)")
    ax1.plot(t, v["com_margin"], label="CoM margin to BoS")
    ax1.axhline(0, color="k", lw=0.6)
    for c, col in COLORS.items():
        m = v["class"] == c
        if m.any():
            ax1.fill_between(t, -0.02, 0.0, where=m, color=col, alpha=0.5, step="mid", lw=0)
    ax1.set_ylabel("margin (m, + inside)")
    ax1.legend(fontsize=8)
    ax1.set_title("Margins to the saddle-space base of support; strip = verdict class")

    ax2.plot(t, v["mos_ml"][:, 0], label="MoS ML left (Hof 2007)")
    ax2.plot(t, v["mos_ml"][:, 1], label="MoS ML right")
    styles = {"heel_toe": "--", "force": ":", "zeni": "-."}
    for k, side, te, det in zip(ev["kind"], ev["side"], ev["t"], ev["detector"]):
        if k == "foot_strike":
            ax2.axvline(te, color="tab:blue" if side == "left" else "tab:red", ls=styles.get(det, "-"), lw=0.8)
    ax2.set_xlabel("time (s)")
    ax2.set_ylabel("MoS (m)")
    ax2.legend(fontsize=8)
    ax2.set_title("Mediolateral margin of stability; foot strikes: -- heel/toe, -. Zeni, : force plate (blue left, red right)")

    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"figure: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
