"""Root conftest: the hypothesis profiles for tests/ and verification/.

Every property test draws its number of examples from the loaded profile (a costly test
takes a stated share of it, ``settings.default.max_examples // 4``), so one setting widens
them all:

* ``ci`` (the default): derandomized, the same 40 examples on every run, so that CI is
  reproducible;
* ``wide``: fresh random examples, 10x as many: ``HYPOTHESIS_PROFILE=wide python -m pytest
  -q tests/``, when changing a tolerance or a numerical routine (two round-off bounds were
  found that way: see the ``@example`` pins in tests/analytic).

``HYPOTHESIS_MAX_EXAMPLES=N`` sets the budget of either profile.
"""
import os

from hypothesis import HealthCheck, settings

_COMMON = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
_BUDGET = os.environ.get("HYPOTHESIS_MAX_EXAMPLES")
settings.register_profile("ci", derandomize=True, max_examples=int(_BUDGET or 40), **_COMMON)
settings.register_profile("wide", derandomize=False, max_examples=int(_BUDGET or 400), **_COMMON)
_PROFILE = os.environ.get("HYPOTHESIS_PROFILE", "ci")
if _PROFILE not in ("ci", "wide"):
    raise ValueError(f"HYPOTHESIS_PROFILE = {_PROFILE!r}: choose 'ci' or 'wide'")
settings.load_profile(_PROFILE)
