"""Team policies behind one interface: the paper's scheduler and the baselines it is compared to.

Every policy has ``plan(robots, targets, *, available, energy_used, previous)
-> Plan`` (:class:`Policy`), so the simulation runs any of them; they are built
by name from a :class:`PolicyContext` (:func:`make_policy`), the names a
scenario's ``policy:`` key and ``frontview compare --policies`` use. Every
policy gets the world through its context and places only at free points
that see their targets:

* ``"paper"``: the paper's scheduler (Section IV.B), with its step-3
  ``assignment`` rule as an option (``greedy``: closest free robot, the
  paper's; ``hungarian``; ``energy``);
* ``"nearest"``: nearest free camera per target, no grouping;
* ``"static"``: cameras on stations planned offline, only panning
  (Matsuyama et al.'s setting);
* ``"acmommt"``: Parker's A-CMOMMT force vectors (Autonomous Robots 2002).

>>> import numpy as np
>>> from frontview import ViewSpec
>>> from frontview.policies import PolicyContext, make_policy
>>> policy = make_policy("nearest", PolicyContext(spec=ViewSpec(0.6, 0.12)))
>>> policy.plan([[0.0, 1.0], [3.0, 3.0]], [[0.0, 0.0, np.pi / 2]]).assignment
array([0])
"""

from __future__ import annotations

from . import acmommt, nearest, paper, static
from .acmommt import AcmommtOptions, AcmommtPolicy, ForceProfile, robot_force, target_force
from .base import Policy, TeamPlan, front_positions, plan_from_observer
from .context import PolicyContext
from .nearest import NearestOptions, NearestPolicy
from .paper import PaperOptions, PaperPolicy
from .registry import (
    POLICIES,
    PolicyChoice,
    make_options,
    make_policy,
    parse_policy_spec,
    policy_names,
    register_policy,
)
from .static import (
    StaticLayout,
    StaticOptions,
    StaticPolicy,
    predict_target_poses,
    static_layout,
)

__all__ = [
    "POLICIES",
    "AcmommtOptions",
    "AcmommtPolicy",
    "ForceProfile",
    "NearestOptions",
    "NearestPolicy",
    "PaperOptions",
    "PaperPolicy",
    "Policy",
    "PolicyChoice",
    "PolicyContext",
    "StaticLayout",
    "StaticOptions",
    "StaticPolicy",
    "TeamPlan",
    "front_positions",
    "make_options",
    "make_policy",
    "parse_policy_spec",
    "plan_from_observer",
    "policy_names",
    "predict_target_poses",
    "register_policy",
    "robot_force",
    "static_layout",
    "target_force",
]

del acmommt, nearest, paper, static
