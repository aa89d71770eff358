"""poise: balance assessment from gait recordings, for numpy and pandas.

Every number comes from the Rust engine (the same functions the ``poise`` CLI calls);
this package only shapes arrays in and out. Task-space frame: x forward, y left, z up,
origin on the ground. SI units: m, s, rad, kg, N.

Vectorised calls take N×2 / N×3 arrays (one row per sample) and return a ``dict`` of
numpy arrays; :func:`to_dataframe` turns any such dict into a pandas DataFrame (pandas is
an optional dependency). The GIL is released while Rust works, so threads help.

Errors raise :class:`PoiseError` subclasses with the engine's message naming the input
and the sample.
"""
from __future__ import annotations

from typing import Any, Dict, Mapping, Optional

import numpy as np

from poise import _poise
from poise._poise import (
    FileError,
    InputError,
    MissingMarkerError,
    PoiseError,
    SettingsError,
    __version__,
    biped_fk,
    bos_margin,
    capture_points,
    default_settings,
    extrapolated_com,
    floating_forward,
    fpe_planar,
    gait_trajectory,
    leg_heights,
    lqr_closed_form,
    polygon_margin,
    preview_gains,
    preview_simulate,
    saddle_evaluate,
    saddle_frame,
    straight_walk_plan,
    zmp_reference,
)

_NAMES = _poise.code_names()
#: Verdict class names, in code order.
CLASSES = tuple(_NAMES["class"])
#: Support phase names, in code order.
PHASES = tuple(_NAMES["phase"])
#: Gait event kinds, in code order.
EVENT_KINDS = ("foot_strike", "foot_off", "heel_rise")
#: Event detectors, in code order.
DETECTORS = ("heel_toe", "zeni", "force")
#: Sides, in code order (left 0, right 1).
SIDES = ("left", "right")

Result = Dict[str, np.ndarray]


def _decode(codes: np.ndarray, names) -> np.ndarray:
    """Names of codes; "?" for a code outside the list (the engine's -1: unknown)."""
    table = np.asarray(list(names) + ["?"], dtype=object)
    codes = np.asarray(codes)
    if codes.size and (codes.min() < -1 or codes.max() >= len(names)):
        codes = np.where((codes >= 0) & (codes < len(names)), codes, len(names))
    # -1 indexes the trailing "?"; numpy indexes with int8 codes directly (no cast).
    return table[codes]


def _verdicts(raw: Dict[str, Any]) -> Result:
    out = dict(raw)
    reasons = out.pop("reason_names")
    out["class_code"] = out["class"]
    out["class"] = _decode(out["class"], CLASSES)
    out["reason"] = _decode(out["reason"], reasons)
    out["phase"] = _decode(out["phase"], PHASES)
    return out


def _events(raw: Dict[str, Any]) -> Result:
    out = dict(raw)
    out["kind"] = _decode(out["kind"], EVENT_KINDS)
    out["side"] = _decode(out["side"], SIDES)
    out["detector"] = _decode(out["detector"], DETECTORS)
    return out


def _steps(raw: Dict[str, Any]) -> Result:
    out = dict(raw)
    out["side"] = _decode(out["side"], SIDES)
    return out


def assess(
    t,
    com,
    left_cop,
    right_cop,
    *,
    com_velocity=None,
    com_acceleration=None,
    left_contact=None,
    right_contact=None,
    cop=None,
    subject: Optional[Mapping[str, float]] = None,
    settings: Optional[Mapping[str, Any]] = None,
    threads: Optional[int] = None,
) -> Result:
    """Assess N samples in order with one Assessor (verdict per row).

    ``t`` (N,) s strictly increasing; ``com``, ``left_cop``, ``right_cop`` (N, 3) m;
    ``com_velocity`` (N, 3) m/s (None: differentiated); ``com_acceleration`` (N, 3) m/s²
    (gives the cart-table ZMP); contacts (N,) bool or codes 0 unknown, 1 off, 2 on,
    3 heel, 4 toe; ``cop`` (N, 2) m measured CoP. ``subject``: mass (kg), height (m),
    leg_length_left/right (m), ... ; ``settings``: see ``default_settings("assessor")``.

    ``threads``: worker threads (None: every core, 1: serial). Long recordings
    (≥ 40 000 samples) are split into chunks, each warmed up on the 2048 samples before
    it; a chunk whose warmed-up state differs from the true one at its start is re-run,
    so the verdicts are the serial run's, bit for bit, whatever ``threads`` is.

    Returns the verdict columns, one row per sample (the engine's Verdict fields: t,
    class, reason, phase, saddle_point, xcom, margins, step_target, ...; NaN where not
    computed); bad samples are verdicts of class ``invalid_input`` with the reason, never
    exceptions.
    """
    raw = _poise.assess(
        t, com, left_cop, right_cop,
        com_velocity=com_velocity, com_acceleration=com_acceleration,
        left_contact=_contact(left_contact), right_contact=_contact(right_contact),
        cop=cop, subject=_plain(subject), settings=_plain(settings), threads=threads,
    )
    raw.pop("_bounds", None)
    raw.pop("_rerun", None)
    return _verdicts(raw)


def assess_markers(
    labels,
    markers,
    rate: float,
    *,
    t0: float = 0.0,
    plates=None,
    subject: Optional[Mapping[str, float]] = None,
    preset: str = "any",
    mapping: Optional[Mapping[str, str]] = None,
    settings: Optional[Mapping[str, Any]] = None,
    front_end: Optional[Mapping[str, Any]] = None,
    threads: Optional[int] = None,
) -> Dict[str, Result]:
    """Assess a whole marker recording: CoM (eq. B.1), CoPs (eq. B.2), contacts and gait
    events from the markers, then one verdict per frame.

    ``labels`` (M,) marker names; ``markers`` (F, M, 3) m, task-space frame, NaN where a
    marker is missing; ``rate`` Hz; ``t0`` s of frame 0; ``plates`` (F, P, 5): fx, fy, fz (N),
    CoP x, y (m). ``preset``: marker naming (any, plugingait, isb, hbm2, opensim,
    fullbody2009); ``mapping``: role name → label overrides (e.g. ``{"left heel": "LCAL"}``).
    ``threads``: as in :func:`assess` (the front end runs serially, the Assessor in
    chunks with exact seams on recordings of ≥ 40 000 frames).

    Returns ``{"verdicts": ..., "events": ..., "steps": ...}``, each a dict of arrays.
    Raises :class:`MissingMarkerError` if a required marker role has no marker.
    """
    raw = _poise.assess_markers(
        [str(x) for x in labels], markers, float(rate), t0=float(t0), plates=plates,
        subject=_plain(subject), preset=preset, mapping=dict(mapping) if mapping else None,
        settings=_plain(settings), front_end=_plain(front_end), threads=threads,
    )
    for k in ("_bounds", "_rerun"):
        raw["verdicts"].pop(k, None)
    return {
        "verdicts": _verdicts(raw["verdicts"]),
        "events": _events(raw["events"]),
        "steps": _steps(raw["steps"]),
    }


def step_advice(pivot, com, com_velocity, heading, *, mass: float = 75.0, height: float = 1.75,
                settings: Optional[Mapping[str, Any]] = None, errors: str = "raise") -> Result:
    """Where to step, per row (Menga 2021 SFPE, Wight 2008 FPE, LIPM capture point).

    ``pivot`` (N, 3) m stance pivot on the ground; ``com`` (N, 3) m; ``com_velocity``
    (N, 3) m/s; ``heading`` (N,) rad; the body from de Leva's tables for ``mass`` (kg)
    and ``height`` (m). ``requirement``: not_required / step / not_enough (no single
    step suffices); ``step_location`` (N, 2) m where it must land; ``sfpe_status`` says
    why. See ``default_settings`` of poise-fpe's StepSettings via ``settings``.
    """
    out = dict(_poise.step_advice(pivot, com, com_velocity, heading, mass=mass, height=height,
                                  settings=_plain(settings), errors=errors))
    out["sfpe_status"] = _decode(out["sfpe_status"], _NAMES["sfpe_status"])
    out["requirement"] = _decode(out["requirement"], _NAMES["requirement"])
    out["step_source"] = _decode(out["step_source"], ("sfpe", "fpe2d"))
    return out


def ik_track(theta0, x_ref, *, xdot_ref=None, dt: float = 0.01, support: str = "left_heel",
             anchor=None, height: float = 1.75, settings: Optional[Mapping[str, Any]] = None) -> Result:
    """Weighted IK (seed 001 eq. 8.31-8.40) of the 15-DOF floating-support model tracking
    a task reference: ``theta0`` (15,) rad; ``x_ref``, ``xdot_ref`` (N, 17) (angles rad,
    positions m; rates per s), ``dt`` s. Returns ``theta`` (N, 15) rad after each step,
    ``status`` and ``max_error`` (task units)."""
    out = dict(_poise.ik_track(theta0, x_ref, xdot_ref=xdot_ref, dt=dt, support=support,
                               anchor=anchor, height=height, settings=_plain(settings)))
    out["status"] = _decode(out["status"], _NAMES["ik_status"])
    return out


def _contact(c):
    if c is None:
        return None
    a = np.asarray(c)
    if a.dtype == bool:
        return np.where(a, 2.0, 1.0)
    return a


def _plain(d):
    return None if d is None else dict(d)


def to_dataframe(result: Mapping[str, Any], index: Optional[str] = "t"):
    """A pandas DataFrame of a result dict: (N, K) columns become ``name_x``, ``name_y``
    (``_z``) columns, lists of names are dropped, ``index`` (if present) becomes the index.

    Requires pandas (``pip install poise[pandas]``).
    """
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("poise.to_dataframe needs pandas: pip install 'poise[pandas]'") from e
    cols: Dict[str, Any] = {}
    n = None
    for k, v in result.items():
        if isinstance(v, list):
            continue
        a = np.asarray(v)
        if a.ndim == 2:
            suffixes = "xyz" if a.shape[1] <= 3 else [str(i) for i in range(a.shape[1])]
            if k == "mos_ml":
                suffixes = ["left", "right"]
            for j in range(a.shape[1]):
                cols[f"{k}_{suffixes[j]}"] = a[:, j]
        elif a.ndim == 1:
            cols[k] = a
        n = len(a) if n is None else n
    # A copy (~0.5 s for 10^6 verdicts): with copy=False even pandas 3 writes through
    # to the result's arrays (test_dataframe_..._does_not_alias_the_result).
    df = pd.DataFrame(cols)
    for k in ("class", "reason", "phase", "kind", "side", "detector"):
        if k in df and not pd.api.types.is_numeric_dtype(df[k]):
            df[k] = df[k].astype("category")
    if index and index in df:
        df = df.set_index(index)
    return df


from poise._io import assess_mcap, import_c3d, read_mcap, write_mcap  # noqa: E402

__all__ = [
    "CLASSES",
    "DETECTORS",
    "EVENT_KINDS",
    "FileError",
    "InputError",
    "MissingMarkerError",
    "PHASES",
    "PoiseError",
    "SIDES",
    "SettingsError",
    "__version__",
    "assess",
    "assess_markers",
    "assess_mcap",
    "biped_fk",
    "bos_margin",
    "capture_points",
    "default_settings",
    "extrapolated_com",
    "floating_forward",
    "fpe_planar",
    "gait_trajectory",
    "ik_track",
    "import_c3d",
    "leg_heights",
    "lqr_closed_form",
    "polygon_margin",
    "preview_gains",
    "preview_simulate",
    "read_mcap",
    "saddle_evaluate",
    "saddle_frame",
    "step_advice",
    "straight_walk_plan",
    "to_dataframe",
    "write_mcap",
    "zmp_reference",
]
