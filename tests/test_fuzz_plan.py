"""Fuzzed ``frontview plan`` requests (issue 18, part 6): a plan, or exit 2 with one line
naming the file and field, never a traceback, never an --out file on failure.

The mutators are those of ``benchmarks/fuzz.py`` (the long run: 10,000 requests);
hypothesis drives them here with a bounded example count.
"""

from __future__ import annotations

import importlib.util
import random
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

_SPEC = importlib.util.spec_from_file_location(
    "frontview_fuzz", Path(__file__).parents[1] / "benchmarks" / "fuzz.py"
)
fuzz = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(fuzz)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 2**32 - 1))
def test_every_request_gives_a_plan_or_one_clean_line(tmp_path, seed):
    text = fuzz.plan_request_text(random.Random(seed))
    status, detail = fuzz.run_plan(text, tmp_path)
    assert status in ("run", "clean"), f"{status} for {text[:300]!r}:\n{detail}"


def test_the_classes_of_issue_18_are_clean_errors(tmp_path):
    base = '{"spec": {"d_opt": 2, "sigma": 0.4}, "robots": [[0, 0]], "targets": [[0, 2, 90]]'
    cases = {
        base + ', "spec": {"d_opt": 2, "sigma": 0.4}}': "duplicate key 'spec'",
        base.replace("0.4", "NaN") + "}": "spec.sigma must be a finite number",
        base.replace("0.4", "1" * 400) + "}": "spec.sigma must be a number of at most 18",
        base.replace("0.4", "null") + "}": "spec.sigma is required (a number), got null",
        base.replace("0.4", "1e-155") + "}": "spec.sigma must be in [2e-06, 2e+06]",
        base.replace("[[0, 0]]", "[[1e300, 0]]") + "}": "robots[0][0] must be within +-1e+09",
        base + ', "previous": {"groups": [], "goals": [], "scores": [], "assignment": [], '
               '"n_robots": 1e15, "n_targets": 0}}': "previous: plan.n_robots must be an integer",
        base + ', "previous": {"groups": [[1e308]], "goals": [[0, 0]], "scores": [1], '
               '"assignment": [0], "n_robots": 1, "n_targets": 1}}':
            "previous: plan.groups[0][0] must be an integer in [0, 1)",
        base.replace('"robots": [[0, 0]]', '"robots": ' + "[" * 1000 + "]" * 1000) + "}":
            "nested 1001 deep; the limit is 16",
    }
    for text, want in cases.items():
        status, detail = fuzz.run_plan(text, tmp_path)
        assert status == "clean" and want in detail, (text[:120], detail)
    status, detail = fuzz.run_plan("\udcff", tmp_path)  # bad UTF-8
    assert status == "clean" and "not UTF-8 text" in detail
