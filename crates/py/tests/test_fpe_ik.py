"""Capture point, planar FPE and step advice (one step / not enough); biped FK,
floating-model forward kinematics and weighted IK."""
from __future__ import annotations

import numpy as np
import pytest

import poise

G = 9.80665


def test_capture_point_matches_lipm():
    com = np.array([[0.0, 0.0, 0.9], [0.1, -0.05, 1.0]])
    vel = np.array([[0.5, 0.1, 0.0], [-0.2, 0.3, 0.0]])
    cp = poise.capture_points(com, vel, ground_z=0.05)
    w0 = np.sqrt(G / (com[:, 2] - 0.05))
    np.testing.assert_allclose(cp["omega0"], w0, rtol=1e-14)
    np.testing.assert_allclose(cp["capture_point"], com[:, :2] + vel[:, :2] / w0[:, None], atol=1e-14)
    with pytest.raises(poise.InputError, match="sample 0"):
        poise.capture_points([[0, 0, -1.0]], [[0, 0, 0.0]])


def test_planar_fpe_point_mass_brings_the_pendulum_to_rest():
    # Independent: point mass over the pivot, horizontal speed v, new leg at angle phi:
    # the impact keeps v cos(phi) (perpendicular to the new leg); rest upright needs
    # (v cos phi)^2 = 2 g h (1 - cos phi) / cos phi; placement h tan(phi). Bisection.
    h, v = 0.9, 0.8
    f = lambda p: (v * np.cos(p)) ** 2 - 2 * G * h * (1 - np.cos(p)) / np.cos(p)  # noqa: E731
    lo, hi = 1e-9, 1.2
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) > 0 else (lo, mid)
    r = poise.fpe_planar([0.0], h, v, 0.0, mass=70.0, inertia=0.0)
    assert r["distance"][0] == pytest.approx(h * np.tan(lo), rel=1e-6)


def test_step_advice_one_step_or_not_enough():
    n = 3
    pivot = np.zeros((n, 3))
    com = np.tile([0.0, 0.0, 0.95], (n, 1))
    vel = np.array([[0.0, 0.0, 0.0], [0.8, 0.0, 0.0], [8.0, 0.0, 0.0]])
    a = poise.step_advice(pivot, com, vel, 0.0, mass=70.0, height=1.7)
    assert a["requirement"][0] == "not_required"
    assert a["requirement"][1] == "step" and np.all(np.isfinite(a["step_location"][1]))
    assert a["step_location"][1, 0] > 0  # forward, the way the CoM moves
    assert a["requirement"][2] == "not_enough"
    w0 = np.sqrt(G / 0.95)
    np.testing.assert_allclose(a["capture_point"][:, 0], vel[:, 0] / w0, rtol=1e-12)
    with pytest.raises(poise.SettingsError, match="mass"):
        poise.step_advice(pivot, com, vel, 0.0, mass=-1.0)


def test_biped_fk_is_mirror_symmetric_and_yaw_invariant_in_height():
    q = np.zeros((2, 14))
    q[1, [3, 10]] = 0.4  # both knees flexed
    q[1, [2, 9]] = -0.2  # hips flexed
    fk = poise.biped_fk(q, height=1.75)
    L, R = fk["left"], fk["right"]
    assert L.shape == (2, 7, 3)
    np.testing.assert_allclose(L[..., 1], -R[..., 1], atol=1e-12)  # mirror in y
    np.testing.assert_allclose(L[..., [0, 2]], R[..., [0, 2]], atol=1e-12)
    assert L[0, 6, 2] < L[1, 6, 2]  # flexed legs lift the meta (closer to the pelvis)
    yaw = q.copy()
    yaw[:, 0] = 0.5  # left hip yaw: the foot turns, its height does not change
    fy = poise.biped_fk(yaw, height=1.75)
    np.testing.assert_allclose(fy["left"][:, 6, 2], L[:, 6, 2], atol=1e-12)


def test_weighted_ik_reaches_a_reachable_target():
    theta_goal = np.zeros(15)
    theta_goal[[5, 6, 12, 13]] = [0.05, -0.05, -0.05, 0.05]
    target = poise.floating_forward(theta_goal[None, :])[0]
    assert target.shape == (17,)
    x_ref = np.tile(target, (1000, 1))  # hold the target: the PI correction pulls theta in
    r = poise.ik_track(np.zeros(15), x_ref, dt=0.01)
    assert r["theta"].shape == (1000, 15) and (r["status"] == "tracking").all()
    assert r["max_error"][-1] < 0.05 * r["max_error"][0]
    assert r["max_error"][100] < r["max_error"][0]
    reached = poise.floating_forward(r["theta"][-1:])[0]
    np.testing.assert_allclose(reached, target, atol=5e-3)
    with pytest.raises(poise.InputError, match="x_ref: expected shape"):
        poise.ik_track(np.zeros(15), np.zeros((3, 16)))
    with pytest.raises(poise.InputError, match="support"):
        poise.ik_track(np.zeros(15), x_ref, support="both")
    assert len(poise.default_settings("ik")["weights"]) == 17
