"""The Dask recipe on a LocalCluster of worker processes equals a serial loop."""
from __future__ import annotations

import numpy as np
import pytest

import poise.dask as pd_recipe


def test_dask_recipe_equals_serial_loop(trials):
    distributed = pytest.importorskip("dask.distributed")
    paths = [str(p) for p in trials]
    serial = [pd_recipe.summarize(pd_recipe.assess_file(p)) for p in paths]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        rows = pd_recipe.assess_files(client, paths)
        full = pd_recipe.assess_files(client, paths[:1], summary=False)
    assert [r["path"] for r in rows] == paths
    for a, b in zip(rows, serial):
        assert a.keys() == b.keys()
        for k in a:
            if isinstance(a[k], float):
                assert a[k] == b[k] or (np.isnan(a[k]) and np.isnan(b[k])), k
            else:
                assert a[k] == b[k], k
    one = pd_recipe.assess_file(paths[0])
    np.testing.assert_array_equal(full[0]["verdicts"]["xcom_margin"], one["verdicts"]["xcom_margin"])
