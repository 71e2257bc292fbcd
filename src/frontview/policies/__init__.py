"""Team policies behind one interface: the paper's scheduler and the baselines it is compared to.

Every policy has ``plan(robots, targets, *, available, energy_used, previous)
-> Plan`` (:class:`Policy`), so the simulator runs any of them; they are built
by name from a :class:`PolicyContext` (:func:`make_policy`), the names a
scenario's ``policy:`` key and ``frontview compare --policies`` use:

* ``"paper"``: the paper's scheduler (Section IV.B), closest free robot;
* ``"energy"``: the same with the energy-aware assignment rule;
* ``"hungarian"``: the same with minimum total travel;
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

from . import acmommt, energy, hungarian, nearest, paper, static
from .acmommt import AcmommtOptions, AcmommtPolicy, ForceProfile, robot_force, target_force
from .base import NoOptions, Policy, TeamPlan, front_positions, plan_from_observer
from .context import PolicyContext
from .energy import EnergyOptions
from .nearest import NearestPolicy
from .registry import (
    POLICIES,
    PolicyChoice,
    PolicyEntry,
    get_policy,
    make_policy,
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
    "EnergyOptions",
    "ForceProfile",
    "NearestPolicy",
    "NoOptions",
    "Policy",
    "PolicyChoice",
    "PolicyContext",
    "PolicyEntry",
    "StaticLayout",
    "StaticOptions",
    "StaticPolicy",
    "TeamPlan",
    "front_positions",
    "get_policy",
    "make_policy",
    "plan_from_observer",
    "policy_names",
    "predict_target_poses",
    "register_policy",
    "robot_force",
    "static_layout",
    "target_force",
]

del acmommt, energy, hungarian, nearest, paper, static
