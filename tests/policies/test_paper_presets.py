"""The named option sets of the paper policy (frontview.policies.paper.PRESETS)."""

from __future__ import annotations

import numpy as np
import pytest

from frontview import ViewSpec
from frontview.policies import PolicyContext, make_policy
from frontview.policies.paper import PRESETS
from frontview.policies.registry import make_options, split_policy_spec

SPEC = ViewSpec(2.0, 0.4)
CTX = PolicyContext(spec=SPEC, max_speeds=np.full(2, 0.25), capacities=np.full(2, 100.0))


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_every_preset_is_a_valid_paper_spec(name):
    kind, options = split_policy_spec(PRESETS[name])
    assert kind == "paper"
    make_options(kind, options)  # raises for a bad key or value
    make_policy(kind, CTX, **options)


def _grouping_over_steps(spec_text, steps=6):
    """Two targets side by side, first served apart: the groups at each of ``steps`` plans."""
    kind, options = split_policy_spec(spec_text)
    policy = make_policy(kind, CTX, **options)
    robots = [[0.0, 2.0], [1.0, 2.0]]
    apart = [[0.0, 0.0, np.pi / 2], [10.0, 0.0, np.pi / 2]]
    side_by_side = [[0.0, 0.0, np.pi / 2], [1.0, 0.0, np.pi / 2]]
    plan = policy.plan(robots, apart)
    out = [plan.groups]
    for _ in range(steps - 1):
        plan = policy.plan(robots, side_by_side, previous=plan)
        out.append(plan.groups)
    return out


def test_calm_never_merges_held_groups_while_stable_and_the_paper_do():
    # side by side, one camera serves both (score 0.97 > 0.5 + 0.2): the paper merges at once,
    # stable as soon as the held partition merges greedily; calm needs a score of
    # threshold + 0.5 = 1 from a merge, which this pair does not reach
    paper = _grouping_over_steps("paper")
    stable = _grouping_over_steps(PRESETS["stable"])
    calm = _grouping_over_steps(PRESETS["calm"])
    assert paper[1] == ((0, 1),)
    assert stable[-1] == ((0, 1),)
    assert all(groups == ((0,), (1,)) for groups in calm)
