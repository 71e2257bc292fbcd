"""score_sample in a world is evaluate_in_view of each observed pair, with or without kernels."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from frontview.evaluation import ViewSpec
from frontview.sim.scoring import score_sample
from frontview.world import _kernels
from frontview.world.visibility import evaluate_in_view

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "world"))
from _world_layouts import random_region


@pytest.mark.parametrize("fast", [True, False])
@pytest.mark.parametrize("seed", range(6))
def test_world_scores_are_evaluate_in_view(seed, fast):
    region = random_region(seed)
    rng = np.random.default_rng(seed)
    m, k = 30, 40
    cams = region.sample_free(m, seed=seed)
    cams[:3] = rng.uniform(-1, 13, (3, 2))  # some cameras outside S: they see nothing
    pan = rng.uniform(-np.pi, np.pi, m)
    targets = np.column_stack([region.sample_free(k, seed=seed + 1),
                               rng.uniform(-np.pi, np.pi, k)])
    observer = rng.integers(-1, m, k)
    present = rng.random(k) < 0.9
    observer[~present] = -1
    spec = ViewSpec(2.0, 0.4, fov=1.2 if seed % 2 else None)
    before = _kernels.use_kernels(fast)
    try:
        cam, each = score_sample(cams, pan, observer, targets, present, spec, region)
    finally:
        _kernels.use_kernels(before)
    seen = observer >= 0
    ref = np.asarray(evaluate_in_view(np.column_stack([cams[observer[seen]], pan[observer[seen]]]),
                                      targets[seen], spec, region), dtype=float)
    np.testing.assert_array_equal(each[seen], ref)
    assert (each[~seen & present] == 0).all() and np.isnan(each[~present]).all()
    assert 0 < (ref > 0).sum() < seen.sum()  # some views blocked or out of the image, some not
    for i in range(m):
        mine = observer == i
        if mine.any():
            assert cam[i] == pytest.approx(np.prod(each[mine]))
        else:
            assert np.isnan(cam[i])
