"""The pipeline caches what the kernels compute: a second call with the same inputs reads the
entry instead of computing, a changed input computes again."""

from __future__ import annotations

import numpy as np
import pytest

from _shared import BRUSSELS as SOIL
from _shared import TRAM as TRACK
from railvib.cache import Cache
from railvib.pipeline.mobilities import transfer_mobilities
from railvib.track_soil import mobility as mobility_module

RECEIVERS = np.array([[4.0, 0.0, 0.0], [8.0, 2.0, 0.0]])


def test_a_second_call_reads_the_cache(tmp_path, monkeypatch):
    cache = Cache(tmp_path)
    first = transfer_mobilities(TRACK, SOIL, [20.0], RECEIVERS, cache=cache)
    assert cache.info().n_entries == 1
    assert first.attrs["cache_key"].startswith("track_soil_mobility-")

    def fail(*args, **kwargs):
        raise AssertionError("recomputed instead of reading the cache")

    monkeypatch.setattr(mobility_module, "_solve", fail)
    again = transfer_mobilities(TRACK, SOIL, [20.0], RECEIVERS, cache=cache)
    np.testing.assert_array_equal(again["mobility"].values, first["mobility"].values)
    assert again.attrs["cache_key"] == first.attrs["cache_key"]
    with pytest.raises(AssertionError, match="recomputed"):     # another frequency: computed
        transfer_mobilities(TRACK, SOIL, [21.0], RECEIVERS, cache=cache)
