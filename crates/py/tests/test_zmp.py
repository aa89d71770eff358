"""ZMP plans, Kajita preview control (gains against a numpy Riccati iteration), the
closed-form LQR, and support-polygon margins."""
from __future__ import annotations

import numpy as np
import pytest

import poise

G = 9.80665


def walk():
    w = poise.straight_walk_plan(4, 0.3, 0.2)
    return w["steps"], w["sides"]


def test_zmp_reference_sits_on_the_feet():
    steps, sides = walk()
    assert steps.shape == (6, 3) and list(sides[:2]) != [sides[0]] * 2
    t = np.linspace(0, 8, 801)
    z = poise.zmp_reference(steps, sides, t)
    np.testing.assert_allclose(z[0], steps[:2, :2].mean(0), atol=1e-12)  # initial stand: between the feet
    # Mid single support of the first step (after the 2 s stand and 0.1 s transfer): on a foot.
    mid = poise.zmp_reference(steps, sides, [2.0 + 0.1 + 0.35])[0]
    assert np.min(np.hypot(*(steps[:, :2] - mid).T)) < 1e-12
    assert z[:, 0].min() >= -1e-12 and z[:, 0].max() <= steps[:, 0].max() + 1e-12


def numpy_preview_feedback(dt=0.005, zc=0.8, qe=1.0, r=1e-6, iters=20000):
    A = np.array([[1, dt, dt * dt / 2], [0, 1, dt], [0, 0, 1]])
    B = np.array([[dt**3 / 6], [dt * dt / 2], [dt]])
    C = np.array([[1, 0, -zc / G]])
    At = np.block([[np.eye(1), C @ A], [np.zeros((3, 1)), A]])
    Bt = np.vstack([C @ B, B])
    Q = np.zeros((4, 4))
    Q[0, 0] = qe
    P = Q.copy()
    for _ in range(iters):  # plain Riccati recursion to its fixed point
        S = np.linalg.inv(r + Bt.T @ P @ Bt)
        P = At.T @ P @ At - At.T @ P @ Bt @ S @ Bt.T @ P @ At + Q
    S = np.linalg.inv(r + Bt.T @ P @ Bt)
    gi = (S @ Bt.T @ P @ np.array([[1], [0], [0], [0]]))[0, 0]
    gx = (S @ Bt.T @ P @ np.vstack([C @ A, A]))[0]
    return gi, gx


def test_preview_gains_match_a_numpy_riccati_iteration():
    g = poise.preview_gains()
    gi, gx = numpy_preview_feedback()
    assert g["gi"] == pytest.approx(gi, rel=1e-6)
    np.testing.assert_allclose(g["gx"], gx, rtol=1e-6)
    assert g["gp"].shape == (320,) and g["gp"][0] == pytest.approx(-g["gi"], rel=1e-12)
    # DESIGN §4: the preview gains sum towards -G_x[0] as N_L grows.
    assert np.sum(g["gp"]) == pytest.approx(-g["gx"][0], rel=1e-2)


def test_preview_simulation_tracks_the_plan_and_obeys_the_cart_table():
    steps, sides = walk()
    t = np.arange(0, 7.0, 0.005)
    ref = poise.zmp_reference(steps, sides, t)
    s = poise.preview_simulate(ref)
    assert s["com"].shape == ref.shape
    np.testing.assert_allclose(s["zmp"], s["com"] - 0.8 / G * s["com_acceleration"], atol=1e-9)
    assert np.max(np.abs(s["zmp"] - ref)) < 0.03  # tracks within a few cm


def test_closed_form_lqr_relations():
    steps, sides = walk()
    t = np.linspace(0, 7.0, 300)
    r = poise.lqr_closed_form(steps, sides, t)
    np.testing.assert_allclose(r["zmp"], r["com"] - 0.8 / G * r["com_acceleration"], atol=1e-6)
    ref = poise.zmp_reference(steps, sides, t)
    assert np.max(np.abs(r["zmp"] - ref)) < 0.1
    np.testing.assert_allclose(np.gradient(r["com"][:, 0], t), r["com_velocity"][:, 0], atol=5e-3)


def test_polygon_margin_of_a_square():
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    d = poise.polygon_margin(sq, [[0.5, 0.5], [0.5, 0.9], [2.0, 0.5], [2.0, 2.0]])
    np.testing.assert_allclose(d, [0.5, 0.1, -1.0, -np.sqrt(2)], atol=1e-12)
    with pytest.raises(poise.InputError, match="vertices"):
        poise.polygon_margin([[0, 0.0]], [[0, 0.0]])
