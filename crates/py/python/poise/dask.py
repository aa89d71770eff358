"""Scale-out recipe: assess many recordings in parallel on ``dask.distributed``, with
poise as the per-file worker.

    from dask.distributed import Client, LocalCluster
    import poise.dask

    with LocalCluster(n_workers=4, threads_per_worker=1) as cluster, Client(cluster) as client:
        table = poise.dask.assess_files(client, paths)     # one row per recording
        per_file = poise.dask.assess_files(client, paths, summary=False)  # full verdicts

Each task opens one file on a worker (C3D/TRC through :func:`poise.import_c3d` and
:func:`poise.assess_markers`, MCAP through :func:`poise.assess_mcap`), so only the small
per-file summaries (or the verdict arrays you ask for) travel back. The engine is
deterministic: the result equals a serial loop over :func:`assess_file`.

Needs ``pip install 'poise[dask]'``.
"""
from __future__ import annotations

import os
from typing import Any, Dict, Iterable, List, Mapping, Optional

import numpy as np

import poise


def assess_file(
    path: str,
    *,
    preset: str = "any",
    subject: Optional[Mapping[str, float]] = None,
    settings: Optional[Mapping[str, Any]] = None,
) -> Dict[str, Any]:
    """Assess one recording (C3D, TRC or MCAP): ``{"path", "verdicts", "events"}``."""
    path = os.fspath(path)
    if path.lower().endswith(".mcap"):
        r = poise.assess_mcap(path, preset=preset, subject=subject, settings=settings)
        return {"path": path, "verdicts": r["verdicts"], "events": r["events"]}
    rec = poise.import_c3d(path)
    if subject is None:
        s = rec.get("subject") or {}
        subject = {k: s[k] for k in ("mass", "height") if s.get(k) is not None} or None
    r = poise.assess_markers(
        rec["labels"], rec["markers"], rec["rate"], t0=float(rec["t"][0]) if len(rec["t"]) else 0.0,
        subject=subject, preset=preset, settings=settings,
    )
    return {"path": path, "verdicts": r["verdicts"], "events": r["events"], "steps": r["steps"]}


def summarize(result: Mapping[str, Any]) -> Dict[str, Any]:
    """One row per recording: sample count, share of each class, margin statistics (m)."""
    v = result["verdicts"]
    n = len(v["t"])
    row: Dict[str, Any] = {"path": result["path"], "samples": n}
    for c in poise.CLASSES:
        row[f"share_{c}"] = float(np.mean(v["class"] == c)) if n else float("nan")
    for k in ("xcom_margin", "com_margin", "capture_margin"):
        x = np.asarray(v[k], dtype=float)
        ok = np.isfinite(x)
        row[f"{k}_min"] = float(x[ok].min()) if ok.any() else float("nan")
        row[f"{k}_median"] = float(np.median(x[ok])) if ok.any() else float("nan")
    row["events"] = len(result["events"]["t"])
    return row


def _task(path: str, summary: bool, kwargs: Dict[str, Any]):
    r = assess_file(path, **kwargs)
    return summarize(r) if summary else r


def assess_files(
    client,
    paths: Iterable[str],
    *,
    summary: bool = True,
    **kwargs: Any,
) -> List[Dict[str, Any]]:
    """Assess every file on the cluster behind ``client`` (a ``dask.distributed.Client``),
    one task per file, results in the order of ``paths``. With ``summary`` each result is
    :func:`summarize`'s row; otherwise the full :func:`assess_file` dict.

    Errors of a file (unreadable, missing markers) are raised here, as in a serial loop.
    """
    paths = [os.fspath(p) for p in paths]
    futures = client.map(_task, paths, summary=summary, kwargs=kwargs, pure=False)
    return client.gather(futures)


def to_dataframe(rows: List[Dict[str, Any]]):
    """The summary rows as a pandas DataFrame indexed by path."""
    import pandas as pd

    return pd.DataFrame(rows).set_index("path")
