"""Files: C3D/TRC import, poise MCAP logs in and out, and the CLI's assess pipeline.

All of it runs the CLI's own Rust library (``poise_cli``), so a file read here and a
file read by ``poise assess`` give the same samples and the same verdicts.
"""
from __future__ import annotations

import os
from typing import Any, Dict, Mapping, Optional, Union

from poise import _poise

PathLike = Union[str, "os.PathLike[str]"]


def import_c3d(path: PathLike) -> Dict[str, Any]:
    """Read a C3D (or OpenSim ``.trc``) recording, converted to metres and the
    task-space frame (x forward, y left, z up).

    Returns ``{"labels", "rate" (Hz), "t" (F,) s, "markers" (F, M, 3) m with NaN where a
    marker is missing, "events", "forces" (per plate: t, force N, moment N·m, cop m),
    "subject", "axes"}``. Raises :class:`poise.FileError` if the file cannot be read.
    """
    return _poise.import_c3d(os.fspath(path))


def read_mcap(path: PathLike) -> Dict[str, Any]:
    """Read a poise MCAP log: the recording in the form of :func:`import_c3d` (from its
    ``poise.MarkerFrame``, ``poise.GaitEvent``, ``poise.ForcePlate`` and ``poise.Subject``
    messages) plus ``"topics"``: every other JSON topic (e.g. ``/poise/verdict``) as
    columns (nested fields joined with dots, null → NaN), ``"end"`` (``complete`` or where
    the file is cut) and ``"skipped"`` (what was not decoded).
    """
    return _poise.read_mcap(os.fspath(path))


def write_mcap(path: PathLike, recording: Mapping[str, Any], *, compression: str = "zstd") -> int:
    """Write a recording dict (``labels``, ``t`` s, ``markers`` (F, M, 3) m, optional
    ``events`` and ``subject``) as a poise MCAP log, atomically. Returns the frame count.
    ``compression``: ``zstd``, ``lz4`` or ``none``.
    """
    return _poise.write_mcap(os.fspath(path), dict(recording), compression=compression)


def assess_mcap(
    path: PathLike,
    *,
    preset: str = "any",
    subject: Optional[Mapping[str, float]] = None,
    settings: Optional[Mapping[str, Any]] = None,
    front_end: Optional[Mapping[str, Any]] = None,
) -> Dict[str, Any]:
    """Run ``poise assess`` on an MCAP log (the CLI's own pipeline): one verdict per input
    sample. The subject comes from the log's ``/subject`` unless given.

    Returns ``{"verdicts": {...columns, "log_time_ns", "com"}, "events": {...},
    "end": ..., "setup_error": ...}``.
    """
    from poise import _events, _verdicts

    raw = _poise.assess_mcap(
        os.fspath(path), preset=preset,
        subject=None if subject is None else dict(subject),
        settings=None if settings is None else dict(settings),
        front_end=None if front_end is None else dict(front_end),
    )
    raw["verdicts"] = _verdicts(raw["verdicts"])
    raw["events"] = _events(raw["events"])
    return raw
