#!/usr/bin/env python3
"""poise-zmp vs peers on the reference scenario of issue 3, in one run.

Makes its own venv (benches/peers/zmp/.venv), pip-installs numpy, scipy, drake
(pydrake ZmpPlanner) and placo (its LIPM with a polygon constraint), runs poise through
`cargo run --release -p poise-zmp --features std --example peer_timing` (JSON with the
very same ZMP knots and support polygons), runs the peers on them, and prints a table
of set-up time, time per sample and max ZMP error with poise's ratio to each.

Usage: python3 benches/peers/zmp/run.py
"""
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
VENV = os.path.join(HERE, ".venv")
PY = os.path.join(VENV, "bin", "python")
PEERS = ["numpy", "scipy", "drake", "placo"]


def ensure_venv():
    if os.environ.get("POISE_PEERS_INSIDE") == "1":
        return
    if not os.path.exists(PY):
        subprocess.check_call([sys.executable, "-m", "venv", VENV])
    probe = subprocess.run([PY, "-c", "import numpy, scipy, pydrake, placo"], capture_output=True)
    if probe.returncode != 0:
        subprocess.call([PY, "-m", "pip", "install", "-q", *PEERS])
    env = dict(os.environ, POISE_PEERS_INSIDE="1")
    sys.exit(subprocess.call([PY, os.path.abspath(__file__)], env=env))


def run_poise():
    env = dict(os.environ)
    env.setdefault("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    out = subprocess.check_output(
        ["cargo", "run", "-q", "--release", "-p", "poise-zmp", "--features", "std", "--example", "peer_timing"],
        cwd=ROOT,
        env=env,
    )
    return json.loads(out)


def zmp_ref(np, knots, t):
    k = np.asarray(knots)
    return np.stack([np.interp(t, k[:, 0], k[:, 1]), np.interp(t, k[:, 0], k[:, 2])], axis=-1)


def scipy_preview(np, cfg):
    """Kajita/Katayama preview control with scipy's DARE and a numpy per-sample loop."""
    from scipy.linalg import solve_discrete_are

    T, zc, g, nl, qe, r = cfg["dt"], cfg["z_c"], cfg["g"], cfg["n_l"], cfg["q_e"], cfg["r"]
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        A = np.array([[1, T, T * T / 2], [0, 1, T], [0, 0, 1]])
        B = np.array([[T**3 / 6], [T * T / 2], [T]])
        C = np.array([[1, 0, -zc / g]])
        At = np.block([[np.eye(1), C @ A], [np.zeros((3, 1)), A]])
        Bt = np.vstack([C @ B, B])
        It = np.array([[1.0], [0], [0], [0]])
        Ft = np.vstack([C @ A, A])
        Qt = np.diag([qe, 0, 0, 0])
        P = solve_discrete_are(At, Bt, Qt, np.array([[r]]))
        S = 1.0 / (r + (Bt.T @ P @ Bt).item())
        gi = S * (Bt.T @ P @ It).item()
        gx = S * (Bt.T @ P @ Ft)
        Ac = At - Bt @ (S * Bt.T @ P @ At)
        X = -Ac.T @ P @ It
        gp = np.empty(nl)
        gp[0] = -gi
        for j in range(1, nl):
            gp[j] = S * (Bt.T @ X).item()
            X = Ac.T @ X
        best = min(best, time.perf_counter() - t0)
    n = cfg["preview"]["samples"]
    t = np.arange(n + nl + 1) * T
    ref = zmp_ref(np, cfg["knots"], t)
    x = np.zeros((3, 2))
    x[0] = ref[0]
    esum = np.zeros(2)
    err = 0.0
    t0 = time.perf_counter()
    for k in range(n):
        p = (C @ x)[0]
        e = p - ref[k]
        esum += e
        err = max(err, float(np.abs(e).max()))
        u = -gi * esum - (gx @ x)[0] - gp @ ref[k + 1 : k + 1 + nl]
        x = A @ x + B @ u[None, :]
    per = (time.perf_counter() - t0) / n
    return {"setup_s": best, "per_sample_s": per, "max_zmp_err_m": err}


def drake_planner(np, cfg):
    from pydrake.all import PiecewisePolynomial, ZmpPlanner

    k = np.asarray(cfg["knots"])
    zmp_d = PiecewisePolynomial.FirstOrderHold(k[:, 0], k[:, 1:].T)
    x0 = np.array([k[0, 1], k[0, 2], 0.0, 0.0])
    Q, R = 100.0 * np.eye(2), 0.01 * np.eye(2)
    best = float("inf")
    for _ in range(5):
        planner = ZmpPlanner()
        t0 = time.perf_counter()
        planner.Plan(zmp_d, x0, cfg["z_c"], cfg["g"], Q, R)
        best = min(best, time.perf_counter() - t0)
    com, comdd = planner.get_nominal_com(), planner.get_nominal_comdd()
    n = cfg["preview"]["samples"]
    ts = np.arange(n) * cfg["dt"]
    ref = zmp_ref(np, cfg["knots"], ts)
    err = 0.0
    t0 = time.perf_counter()
    for i, t in enumerate(ts):
        c = com.value(t)[:, 0]
        a = comdd.value(t)[:, 0]
        y = c - cfg["z_c"] / cfg["g"] * a
        err = max(err, float(np.abs(y - ref[i]).max()))
    per = (time.perf_counter() - t0) / n
    return {"setup_s": best, "per_sample_s": per, "max_zmp_err_m": err}


def placo_mpc(np, cfg):
    """PlaCo's LIPM: ZMP soft targets, jerk regularisation, ZMP hard-constrained to the
    support polygon (PlaCo wants clockwise vertices), re-solved every 0.05 s tick."""
    import placo

    m = cfg["mpc"]
    dt, N, ticks = m["dt"], m["horizon"], m["ticks"]
    w2 = cfg["g"] / cfg["z_c"]
    polys = [[np.array(v) for v in reversed(p)] for p in cfg["mpc_polygons"]]
    ref = zmp_ref(np, cfg["knots"], np.arange(ticks + N + 2) * dt)
    pos, vel, acc = ref[0].copy(), np.zeros(2), np.zeros(2)
    err, margin_min, setup = 0.0, float("inf"), None
    t_all = time.perf_counter()
    for k in range(ticks):
        t0 = time.perf_counter()
        pb = placo.Problem()
        lipm = placo.LIPM(pb, dt, N, k * dt, pos, vel, acc)
        for i in range(1, N + 1):
            z = lipm.zmp(i, w2)
            pb.add_constraint(z == ref[k + i]).configure("soft", 1.0)
            pb.add_constraint(placo.PolygonConstraint.in_polygon_xy(z, polys[k + i], 0.0))
        for i in range(N):
            pb.add_constraint(lipm.jerk(i) == np.zeros(2)).configure("soft", 1e-6)
        if setup is None:
            setup = time.perf_counter() - t0
        pb.solve()
        tr = lipm.get_trajectory()
        t1 = (k + 1) * dt
        pos, vel, acc = tr.pos(t1), tr.vel(t1), tr.acc(t1)
        z = tr.zmp(t1, w2)
        err = max(err, float(np.abs(z - ref[k + 1]).max()))
    per = (time.perf_counter() - t_all) / ticks
    return {"setup_s": setup, "per_sample_s": per, "max_zmp_err_m": err}


def fmt_t(s):
    if s is None:
        return "-"
    for unit, f in (("s", 1.0), ("ms", 1e3), ("µs", 1e6), ("ns", 1e9)):
        if s * f >= 1.0:
            return f"{s * f:.3g} {unit}"
    return f"{s * 1e9:.3g} ns"


def main():
    ensure_venv()
    import numpy as np

    cfg = run_poise()
    rows = []
    peers = [
        ("preview (Kajita, N_L=320)", cfg["preview"], "numpy/scipy", lambda: scipy_preview(np, cfg)),
        ("closed-form LQR (Tedrake)", cfg["closed_form"], "drake ZmpPlanner", lambda: drake_planner(np, cfg)),
        ("constrained MPC (1.6 s)", cfg["mpc"], "placo LIPM", lambda: placo_mpc(np, cfg)),
    ]
    for name, mine, peer, fn in peers:
        try:
            theirs = fn()
        except Exception as e:  # report, don't hide
            theirs = {"error": f"{type(e).__name__}: {e}"}
        rows.append((name, mine, peer, theirs))
    print()
    print("| method | impl | set-up | per sample | max ZMP err | poise speed-up set-up | poise speed-up per sample |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for name, mine, peer, theirs in rows:
        print(f"| {name} | poise | {fmt_t(mine['setup_s'])} | {fmt_t(mine['per_sample_s'])} | {mine['max_zmp_err_m'] * 1e3:.2f} mm | | |")
        if "error" in theirs:
            print(f"| {name} | {peer} | failed: {theirs['error']} | | | | |")
            continue
        r_setup = theirs["setup_s"] / mine["setup_s"] if mine["setup_s"] else float("nan")
        r_step = theirs["per_sample_s"] / mine["per_sample_s"] if mine["per_sample_s"] else float("nan")
        print(
            f"| {name} | {peer} | {fmt_t(theirs['setup_s'])} | {fmt_t(theirs['per_sample_s'])} | "
            f"{theirs['max_zmp_err_m'] * 1e3:.2f} mm | {r_setup:.1f}× | {r_step:.1f}× |"
        )
    print()
    print(f"MPC min ZMP margin inside the support polygon (poise): {cfg['mpc']['min_polygon_margin_m'] * 1e3:.2f} mm")


if __name__ == "__main__":
    main()
