"""Saddle frame, potential, XCoM and BoS margins against independent numpy computations
(Tiseo 2018 eq. 1-4, 9, A.2-A.5 as DESIGN §3 states them; Hof 2005 XCoM)."""
from __future__ import annotations

import numpy as np
import pytest

import poise

G = 9.80665
RNG = np.random.default_rng(7)


def postures(n=200):
    """Random walking-like postures: feet 0.1-0.4 m apart at any heading."""
    mid = RNG.uniform(-2, 2, (n, 2))
    ang = RNG.uniform(-np.pi, np.pi, n)
    d = RNG.uniform(0.15, 0.4, n)
    u = np.c_[np.cos(ang), np.sin(ang)]  # p_R -> p_L
    left = mid + 0.5 * d[:, None] * u
    right = mid - 0.5 * d[:, None] * u
    hl = RNG.uniform(0.85, 1.0, n)
    hr = RNG.uniform(0.85, 1.0, n)
    com = np.c_[mid + RNG.normal(0, 0.05, (n, 2)), RNG.uniform(0.8, 0.95, n)]
    vel = np.c_[RNG.normal(0, 0.6, (n, 2)), RNG.normal(0, 0.05, n)]
    return left, right, hl, hr, com, vel


def frame_numpy(left, right, hl, hr):
    d = left - right
    D = np.hypot(d[:, 0], d[:, 1])
    u = d / D[:, None]
    xh = np.c_[u[:, 1], -u[:, 0]]
    t = 0.5 + (hr**2 - hl**2) / (2 * D**2)
    s0 = right + t[:, None] * d
    return s0, xh, u, np.arctan2(xh[:, 1], xh[:, 0]), D


def to_ss(p, s0, xh, u):
    r = p - s0
    return np.c_[np.sum(r * xh, 1), np.sum(r * u, 1)]


def test_saddle_frame_matches_vector_form():
    left, right, hl, hr, _, _ = postures()
    f = poise.saddle_frame(left, right, hl, hr)
    s0, xh, u, lam, D = frame_numpy(left, right, hl, hr)
    np.testing.assert_allclose(f["origin"], s0, atol=1e-12)
    np.testing.assert_allclose(f["x_axis"], xh, atol=1e-12)
    np.testing.assert_allclose(f["y_axis"], u, atol=1e-12)
    np.testing.assert_allclose(f["heading"], lam, atol=1e-12)
    np.testing.assert_allclose(f["cop_distance"], D, atol=1e-12)
    assert f["valid"].all() and f["origin"].shape == (200, 2)


def bos_border(dh, rl, rr, m=20000):
    """Dense polyline of the BoS border in SS (eq. 9 ruling): strip |x| <= dh cut by the
    disc of r_L above y = 0 and of r_R below (a half disc where r < dh)."""
    parts = []
    for r, sgn in ((rl, 1.0), (rr, -1.0)):
        a = np.arcsin(min(dh / r, 1.0))
        ang = np.linspace(-a, a, m)
        parts.append(np.c_[r * np.sin(ang), sgn * r * np.cos(ang)])
        if r > dh:  # the strip's sides, from y = 0 to the disc
            ys = sgn * np.linspace(0, np.sqrt(r * r - dh * dh), m)
            parts += [np.c_[np.full(m, dh), ys], np.c_[np.full(m, -dh), ys]]
    wl, wr = min(rl, dh), min(rr, dh)  # half widths on either side of y = 0
    lo, hi = min(wl, wr), max(wl, wr)
    xs = np.linspace(lo, hi, m)
    parts += [np.c_[xs, np.zeros(m)], np.c_[-xs, np.zeros(m)]]
    return np.vstack(parts)


def margin_numpy(p, dh, rl, rr):
    border = bos_border(dh, rl, rr)
    dist = np.min(np.hypot(*(border - p).T))
    r = rl if p[1] >= 0 else rr
    inside = abs(p[0]) <= dh and p @ p <= r * r
    return dist if inside else -dist


def test_evaluate_xcom_potential_and_margins_match_numpy():
    left, right, hl, hr, com, vel = postures(60)
    mass = 70.0
    s = poise.saddle_evaluate(left, right, hl, hr, com, vel, mass)
    s0, xh, u, lam, D = frame_numpy(left, right, hl, hr)
    c_ss = to_ss(com[:, :2], s0, xh, u)
    np.testing.assert_allclose(s["com_ss"][:, :2], c_ss, atol=1e-12)
    np.testing.assert_allclose(s["com_ss"][:, 2], com[:, 2], atol=0)
    left_side = c_ss[:, 1] >= 0
    np.testing.assert_array_equal(s["side"], np.where(left_side, 0, 1))
    h = np.where(left_side, hl, hr)
    p = np.where(left_side[:, None], left, right)
    # eq. 3 and 2: h_CoM = sqrt(h^2 - |c - p|^2), U = M g h_CoM; eq. 4 force.
    rho2 = np.sum((com[:, :2] - p) ** 2, 1)
    hcom = np.sqrt(h**2 - rho2)
    np.testing.assert_allclose(s["h_com"], hcom, rtol=1e-12)
    np.testing.assert_allclose(s["potential_energy"], mass * G * hcom, rtol=1e-12)
    np.testing.assert_allclose(s["force"], mass * G * (com[:, :2] - p) / hcom[:, None], rtol=1e-10)
    # Hof 2005: XCoM = c + v / sqrt(g / l), l = the supporting leg (default setting).
    w0 = np.sqrt(G / h)
    np.testing.assert_allclose(s["omega0"], w0, rtol=1e-14)
    xcom = com[:, :2] + vel[:, :2] / w0[:, None]
    np.testing.assert_allclose(s["xcom"], xcom, atol=1e-12)
    x_ss = to_ss(xcom, s0, xh, u)
    np.testing.assert_allclose(s["xcom_ss"], x_ss, atol=1e-12)
    # eq. 9: r_i = |p_i - s0|, d_h = 0.10 m; margins by brute force over the border.
    rl = np.hypot(*(left - s0).T)
    rr = np.hypot(*(right - s0).T)
    np.testing.assert_allclose(s["bos_r_left"], rl, atol=1e-12)
    np.testing.assert_allclose(s["bos_r_right"], rr, atol=1e-12)
    for i in range(len(com)):
        want_c = margin_numpy(c_ss[i], 0.10, rl[i], rr[i])
        want_x = margin_numpy(x_ss[i], 0.10, rl[i], rr[i])
        assert s["com_margin"][i] == pytest.approx(want_c, abs=2e-4)
        assert s["xcom_margin"][i] == pytest.approx(want_x, abs=2e-4)
        assert s["com_inside"][i] == (want_c > 0)


def test_bos_margin_of_points_matches_evaluate():
    left, right, hl, hr, com, vel = postures(50)
    s = poise.saddle_evaluate(left, right, hl, hr, com, vel, 70.0)
    b = poise.bos_margin(left, right, hl, hr, s["xcom"])
    np.testing.assert_allclose(b["margin"], s["xcom_margin"], atol=1e-12)
    np.testing.assert_array_equal(b["inside"], s["xcom_inside"])


def test_extrapolated_com_and_leg_heights():
    com = np.array([[0.1, 0.0, 0.9], [0.0, 0.2, 0.8]])
    vel = np.array([[1.0, 0.1, 0.0], [0.0, -0.3, 0.0]])
    x = poise.extrapolated_com(com, vel, 0.9)
    np.testing.assert_allclose(x, com[:, :2] + vel[:, :2] * np.sqrt(0.9 / G), atol=1e-14)
    h = poise.leg_heights(np.zeros((2, 2)), [1.0, 0.1], com[:, :2])
    assert h["h_com"][0] == pytest.approx(np.sqrt(1 - 0.01), abs=1e-14)
    assert np.isnan(h["h_com"][1]) and h["overshoot"][1] == pytest.approx(0.1, abs=1e-14)


def test_settings_by_serde_and_unknown_keys():
    left, right, hl, hr, com, vel = postures(5)
    a = poise.saddle_evaluate(left, right, hl, hr, com, vel, 70.0, settings={"heel_to_cop": 0.05})
    b = poise.saddle_evaluate(left, right, hl, hr, com, vel, 70.0)
    assert not np.allclose(a["xcom_margin"], b["xcom_margin"])
    fixed = poise.saddle_evaluate(left, right, hl, hr, com, vel, 70.0, settings={"xcom_length": {"Fixed": 1.0}})
    np.testing.assert_allclose(fixed["omega0"], np.sqrt(G), rtol=1e-15)
    with pytest.raises(poise.SettingsError, match="heel_to_cp.*unknown setting.*heel_to_cop"):
        poise.saddle_evaluate(left, right, hl, hr, com, vel, 70.0, settings={"heel_to_cp": 0.05})
    with pytest.raises(poise.SettingsError, match="gravity"):
        poise.saddle_frame(left, right, hl, hr, settings={"gravity": -1})
    assert poise.default_settings("saddle")["heel_to_cop"] == 0.10


def test_bad_input_names_the_input_and_the_sample():
    left, right, hl, hr, com, vel = postures(10)
    with pytest.raises(poise.InputError, match=r"right: expected shape \(N, 2\), got \(10, 3\)"):
        poise.saddle_frame(left, np.zeros((10, 3)), hl, hr)
    with pytest.raises(poise.InputError, match="com: has 9 rows"):
        poise.saddle_evaluate(left, right, hl, hr, com[:9], vel, 70.0)
    bad = left.copy()
    bad[4, 1] = np.nan
    with pytest.raises(poise.InputError, match=r"sample 4: left CoP p_L \(m\) is not finite"):
        poise.saddle_frame(bad, right, hl, hr)
    f = poise.saddle_frame(bad, right, hl, hr, errors="nan")
    assert not f["valid"][4] and f["valid"].sum() == 9 and np.isnan(f["origin"][4]).all()
    assert "not finite" in f["error"][4]
    with pytest.raises(poise.InputError, match="sample 0: feet together"):
        poise.saddle_frame(left[:1], left[:1], 1.0, 1.0)
    with pytest.raises(poise.InputError, match="expected an array of numbers"):
        poise.saddle_frame("abc", right, hl, hr)
    with pytest.raises(poise.InputError, match="h_left: expected 10 values"):
        poise.saddle_frame(left, right, hl[:3], hr)
    assert issubclass(poise.InputError, ValueError)


def test_gait_trajectory_is_periodic_and_supported():
    g = poise.gait_trajectory(np.linspace(0, 2, 201))
    assert g["com"].shape == (201, 3) and set(np.unique(g["stance"])) <= {0, 1}
    # eq. 5: lateral position A_y cos(pi f t); A_y of eq. 6 as printed: d_SW v/(2 pi d_SL^2).
    a = 0.10 * 1.2 / (2 * np.pi * 0.70**2)
    f = 1.2 / 0.70
    np.testing.assert_allclose(g["com"][:, 1], a * np.cos(np.pi * f * g["t"]), atol=1e-12)
