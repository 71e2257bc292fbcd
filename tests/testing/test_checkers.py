"""The shipped conformance checkers pass every registered implementation and catch broken ones."""

from __future__ import annotations

import numpy as np
import pytest

from frontview import ViewSpec
from frontview.bodies import BODIES, UnicycleBody
from frontview.controllers import CONTROLLERS, TrackingController
from frontview.perception import LOCALIZERS, TARGET_ESTIMATORS, TRACKERS, PerfectTargets
from frontview.policies import POLICIES, NearestPolicy, PolicyContext
from frontview.targets import ConstantVelocity
from frontview.testing import (
    ConformanceError,
    check_body,
    check_controller,
    check_estimator,
    check_localizer,
    check_policy,
    check_tracker,
)

CONTEXT = PolicyContext(spec=ViewSpec(0.6, 0.12), robots=[[0, 0, 0], [2, 0, 1], [0, 2, -1],
                                                            [2, 2, 3]],
                        targets=[ConstantVelocity(start=(1, 1), velocity=(0.05, 0))],
                        duration=5.0)


@pytest.mark.parametrize("name", sorted(POLICIES))
def test_every_policy_conforms(name):
    cls = POLICIES[name]
    check_policy(lambda: cls.from_context(CONTEXT, cls.Options()))


@pytest.mark.parametrize("name", sorted(BODIES))
def test_every_body_conforms(name):
    check_body(BODIES[name])


@pytest.mark.parametrize("name", sorted(CONTROLLERS))
def test_every_controller_conforms(name):
    check_controller(CONTROLLERS[name]())


@pytest.mark.parametrize("name", sorted(TARGET_ESTIMATORS))
def test_every_target_estimator_conforms(name):
    check_estimator(TARGET_ESTIMATORS[name])


@pytest.mark.parametrize("name", sorted(TRACKERS))
def test_every_tracker_conforms(name):
    check_tracker(TRACKERS[name])


class _Forgetful:
    """Confirms nothing: a 'tracker' that drops every detection."""

    def update(self, scan, views):
        from frontview.perception import TrackSet

        return TrackSet.empty(scan.time)


def test_a_tracker_that_confirms_nothing_fails():
    with pytest.raises(ConformanceError, match="two confirmed tracks"):
        check_tracker(_Forgetful)


@pytest.mark.parametrize("name", sorted(LOCALIZERS))
def test_every_localizer_conforms(name):
    extra = {"beacons": [[0.0, 0.0], [3.0, 0.0], [0.0, 3.0]]} if name == "beacon" else {}
    check_localizer(lambda: LOCALIZERS[name](**extra))


class _ObservesWithUnavailable(NearestPolicy):
    def plan(self, robots, targets, **kw):
        kw["available"] = None  # ignores the flags: robot 1 may be picked
        return super().plan(robots, targets, **kw)


def test_a_policy_that_ignores_availability_fails():
    with pytest.raises(ConformanceError, match="unavailable robot"):
        check_policy(lambda: _ObservesWithUnavailable(spec=ViewSpec(0.6, 0.12)))


class _Speeding(UnicycleBody):
    name = "speeding"

    def step(self, state, command, dt, *, halt=None):
        out = super().step(state, command, dt, halt=halt)
        moved = out.state.copy()
        moved[:, 0] += 1.0  # teleports
        return type(out)(moved, out.distance + 1.0, out.turned)


def test_a_body_that_breaks_its_limits_fails():
    with pytest.raises(ConformanceError, match=r"moved|max_speed"):
        check_body(_Speeding)


class _Lazy(TrackingController):
    def _law(self, state, goals, goal_velocities, limits):
        return np.full((len(state), 2), 0.01)


def test_a_controller_that_never_stops_fails():
    with pytest.raises(ConformanceError, match=r"\(0, 0\)"):
        check_controller(_Lazy())


class _Noisy(PerfectTargets):
    def estimate(self, t, true_targets, rng):
        noise = np.random.default_rng().normal(size=(len(true_targets), 3))
        return np.asarray(true_targets) + noise


def test_an_estimator_that_ignores_its_stream_fails():
    with pytest.raises(ConformanceError, match="different estimates"):
        check_estimator(_Noisy)
