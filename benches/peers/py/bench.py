"""poise (vectorised, Rust) vs plain numpy vs gaitalytics on margins of stability.

1. 10^6 samples of walking (eq. 5-7 gait generator): poise.assess (full verdicts) on one
   thread and on every core (chunks with exact seams: the same verdicts), quiet standing
   (no FPE: the wheel's own overhead shows), and poise.saddle_evaluate (frame, XCoM, BoS
   margins) vs the same XCoM, saddle frame, BoS margin and Hof MoS in plain numpy
   (vectorised, no Python loop).
2. One real recording (gaitalytics' treadmill_events.c3d): poise.assess_markers on the
   whole trial vs gaitalytics' SpatialFeatures (its margin of stability per cycle).
3. The same recording played back-to-back up to 10^6 frames: assess_markers end to end
   (marker front end with events and filters, then the Assessor), 1 thread and all cores
   - issue #8's "vectorised assess of 10^6 samples <= 1 s" (printed as the target line);
   the synthetic walk of 1. is its stress case (the SFPE asked on 60 % of samples).
"""
from __future__ import annotations

import os
import pathlib
import statistics
import sys
import time

import numpy as np

import poise

G = 9.80665
ROOT = pathlib.Path(__file__).resolve().parents[3]
DATA = ROOT.parent / "shared" / "data"


CPU = {}  # scenario -> CPU seconds (all threads) of its fastest run


def best(f, repeat=3, name=None):
    """Fastest and median wall time of `repeat` runs, and the last result; the fastest
    run's CPU time (every thread of the process) goes to CPU[name]."""
    ts, cpu = [], []
    out = None
    for _ in range(repeat):
        c0, t0 = time.process_time(), time.perf_counter()
        out = f()
        ts.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    if name:
        CPU[name] = cpu[ts.index(min(ts))]
    return min(ts), statistics.median(ts), out


def numpy_margins(left, right, h, com, vel, dh=0.10):
    """Saddle frame (vector form), XCoM with l = support leg, BoS signed distance, MoS ML."""
    d = left - right
    D = np.hypot(d[:, 0], d[:, 1])
    u = d / D[:, None]
    xh = np.c_[u[:, 1], -u[:, 0]]
    s0 = right + 0.5 * d  # equal legs: t = 1/2
    r = com[:, :2] - s0
    y = np.sum(r * u, 1)
    lsup = np.where(y >= 0, h, h)
    w0 = np.sqrt(G / lsup)
    xcom = com[:, :2] + vel[:, :2] / w0[:, None]
    rx = xcom - s0
    px, py_ = np.sum(rx * xh, 1), np.sum(rx * u, 1)
    rad = np.where(py_ >= 0, np.hypot(*(left - s0).T), np.hypot(*(right - s0).T))
    # Signed distance to {|x| <= dh} ∩ {x^2 + y^2 <= r^2} (per half plane).
    ax = np.abs(px)
    rho = np.hypot(px, py_)
    inside = (ax <= dh) & (rho <= rad)
    d_strip = dh - ax
    d_disc = rad - rho
    corner_y = np.sqrt(np.maximum(rad**2 - dh**2, 0))
    d_corner = np.hypot(ax - dh, np.abs(py_) - corner_y)
    out_dist = np.where(
        (ax > dh) & (np.abs(py_) <= corner_y), ax - dh,
        np.where((rho > rad) & (ax <= dh * rho / rad), rho - rad, d_corner))
    margin = np.where(inside, np.minimum(d_strip, d_disc), -out_dist)
    mos_l = left[:, 1] - xcom[:, 1]
    mos_r = xcom[:, 1] - right[:, 1]
    return xcom, margin, mos_l, mos_r


def fpe_calls(v):
    """Samples whose verdict asked the FPE (src/assess/classify.rs): the XCoM outside the
    BoS and no step under way (eq. 7 landing) that covers it."""
    asked = (v["xcom_margin"] < 0) & ~(v["landing_margin"] >= 0)
    return int(asked.sum()), float(asked.mean())


def synthetic(n):
    t = np.arange(n) * 0.01
    g = poise.gait_trajectory(t)
    left = np.c_[g["left"], np.zeros(n)]
    right = np.c_[g["right"], np.zeros(n)]
    return t, g["com"], g["com_velocity"], left, right


def main() -> int:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    t, com, vel, left, right = synthetic(n)
    h = poise.default_settings("gait")["leg_length"]
    rows = []
    subject = {"leg_length_left": h, "leg_length_right": h}
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    print(f"machine: {cores} cores; load average at start {os.getloadavg()[0]:.2f}")
    walk = lambda k: poise.assess(t, com, left, right, com_velocity=vel, subject=subject, threads=k)  # noqa: E731
    serial, parallel = "poise.assess walking, threads=1 (full verdict)", f"poise.assess walking, threads={cores} (all cores)"
    tb, tm, v = best(lambda: walk(1), name=serial)
    rows.append((serial, n, tb, tm))
    tpar, tparm, vp = best(lambda: walk(None), name=parallel)
    rows.append((parallel, n, tpar, tparm))
    same = all(np.array_equal(v[k], vp[k], equal_nan=v[k].dtype.kind == "f") for k in v)
    print(f"check: walking verdicts on {cores} threads equal the serial run's: {same}")
    fpe = {"walking": fpe_calls(v)}
    # The same walk with the generator's stance as contacts (counted, not timed): the
    # Assessor then knows the step under way (eq. 7), but the generator's swing foot is
    # already at its eq. 7 landing, so that step covers no more than the BoS does.
    on, off = np.full(n, 2), np.full(n, 1)
    st = poise.gait_trajectory(t)["stance"]
    vc = poise.assess(t, com, left, right, com_velocity=vel, subject=subject,
                      left_contact=np.where(st == 0, on, off), right_contact=np.where(st == 1, on, off))
    fpe["walking, stance as contacts"] = fpe_calls(vc)
    stand = np.tile([0.0, 0.0, 0.95], (n, 1))
    sl, sr = np.tile([0.0, 0.1, 0.0], (n, 1)), np.tile([0.0, -0.1, 0.0], (n, 1))
    zero = np.zeros_like(stand)
    for k, label in ((1, "threads=1"), (None, f"threads={cores}")):
        name = f"poise.assess quiet standing, {label} (no FPE)"
        tq, tqm, _ = best(lambda: poise.assess(t, stand, sl, sr, com_velocity=zero, threads=k), name=name)
        rows.append((name, n, tq, tqm))
    ts, tsm, s = best(lambda: poise.saddle_evaluate(left[:, :2], right[:, :2], h, h, com, vel, 70.0))
    rows.append(("poise.saddle_evaluate (frame, U, XCoM, margins)", n, ts, tsm))
    tn, tnm, (xc, marg, ml, mr) = best(lambda: numpy_margins(left[:, :2], right[:, :2], h, com, vel))
    rows.append(("plain numpy (frame, XCoM, BoS margin, MoS ML)", n, tn, tnm))
    for k, (c, share) in fpe.items():
        print(f"FPE: {k}: {c} of {n} samples ask the foot placement estimator ({100 * share:.1f} %)")
    err_x = np.nanmax(np.abs(xc - s["xcom"]))
    err_m = np.nanmax(np.abs(marg - s["xcom_margin"]))
    print(f"check: max |XCoM numpy - poise| = {err_x:.2e} m, max |margin numpy - poise| = {err_m:.2e} m")

    trial = DATA / "gaitalytics" / "treadmill_events.c3d"
    rec_rows = []
    long_rows = []
    if trial.exists():
        rec = poise.import_c3d(trial)
        f = rec["markers"].shape[0]
        tp, tpm, _ = best(lambda: poise.assess_markers(rec["labels"], rec["markers"], rec["rate"],
                                                       subject={"mass": 55.3, "height": 1.72}))
        tio, tiom, _ = best(lambda: poise.import_c3d(trial))
        rec_rows.append(("poise.import_c3d + assess_markers", f, tp + tio, tpm + tiom))
        long_rows.extend(recording_repeated(rec, n, cores))
        try:
            ga = gaitalytics_mos(trial)
            if ga is not None:
                rec_rows.append(("gaitalytics load + segment + SpatialFeatures", f, ga[0], ga[1]))
        except Exception as e:  # a peer failing is reported, not fatal
            print(f"gaitalytics: failed: {type(e).__name__}: {e}")
    else:
        print(f"SKIPPED: {trial} not found")

    print()
    print(f"{'scenario':52s} {'samples':>9s} {'best s':>9s} {'median s':>9s} {'CPU s':>7s} {'µs/sample':>10s} {'ratio':>8s}")
    for group in (rows, rec_rows, long_rows):
        base = group[0][2] if group else 1.0
        for name, k, b, m in group:
            cpu = f"{CPU[name]:7.3f}" if name in CPU else f"{'':7s}"
            print(f"{name:52s} {k:9d} {b:9.3f} {m:9.3f} {cpu} {1e6 * b / k:10.3f} {b / base:8.2f}")
    print("ratio = time / first row of its group (poise); > 1 means slower than poise;"
          " CPU s = CPU time of every thread in the fastest run")
    # On a shared machine the parallel wall time says how much core the others left;
    # CPU / threads is what the same work takes on idle cores.
    print(f"walking serial / parallel (wall): {tb / tpar:.2f}x on {cores} cores; parallel CPU / serial CPU"
          f" {CPU[parallel] / CPU[serial]:.3f}; on {cores} idle cores ~{CPU[parallel] / cores:.2f} s;"
          f" load average at end {os.getloadavg()[0]:.2f}")
    # Issue #8's target: the vectorised assess of 10^6 samples of a recording (the one
    # gaitalytics is run on), every core, <= 1 s. The synthetic walk, whose contacts are
    # unknown and whose samples ask the SFPE 60 % of the time, is the stress case.
    if long_rows:
        name, k, b, _ = long_rows[-1]
        print(f"target (#8): {name}: {b:.3f} s for {k} samples, <= 1 s: {'met' if b <= 1.0 else 'NOT met'};"
              f" stress case {parallel}: {tpar:.3f} s")
    return 0


def recording_repeated(rec, n, cores):
    """The real recording played back-to-back up to n frames (the pelvis and foot markers
    the front end reads): assess_markers end to end (front end, serial, then the
    Assessor, chunked), one thread and every core. On real walking the FPE is asked
    rarely (printed), unlike the synthetic walk above, where the contacts are unknown."""
    k = 22  # LASIS … RMT5: pelvis and feet of this marker set
    labels = rec["labels"][:k]
    frames = rec["markers"][:, :k, :]
    reps = -(-n // frames.shape[0])
    big = np.ascontiguousarray(np.tile(frames, (reps, 1, 1))[:n])
    rows, v = [], None
    for th, label in ((1, "threads=1"), (None, f"threads={cores}")):
        name = f"poise.assess_markers recording x{reps}, {label}"
        tb, tm, out = best(lambda: poise.assess_markers(labels, big, rec["rate"],
                                                          subject={"mass": 55.3, "height": 1.72},
                                                          threads=th), repeat=2, name=name)
        rows.append((name, n, tb, tm))
        v = out["verdicts"]
    c, share = fpe_calls(v)
    print(f"FPE: recording x{reps}: {c} of {n} frames ask the foot placement estimator ({100 * share:.1f} %)")
    return rows


def gaitalytics_mos(trial):
    try:
        from gaitalytics import api, features
    except ImportError:
        print("gaitalytics: not installed, skipped")
        return None
    import tempfile

    cfg = tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False)
    cfg.write("""analysis:
  markers: []
mapping:
  markers:
    l_heel: "LHEE"
    r_heel: "RHEE"
    l_toe: "LMT2"
    r_toe: "RMT2"
    l_ant_hip: "LASIS"
    r_ant_hip: "RASIS"
    l_post_hip: "LPSIS"
    r_post_hip: "RPSIS"
""")
    cfg.close()
    config = api.load_config(cfg.name)

    def run():
        trial_ = api.load_c3d_trial(trial, config)
        cycles = api.segment_trial(trial_)
        return api.calculate_features(cycles, config, methods=[features.SpatialFeatures])

    tb, tm, out = best(run, repeat=2)
    names = [str(x) for x in out.coords["feature"].values]
    mos = [x for x in names if "margin" in x.lower() or "mos" in x.lower()]
    print(f"gaitalytics: {len(names)} features {names}; margin-of-stability features: {mos[:6]}"
          " (gaitalytics computes MoS only from an XCOM marker exported by the lab software;"
          " this recording has none, so its row times load + segmentation + spatial features)")
    return tb, tm


if __name__ == "__main__":
    sys.exit(main())
