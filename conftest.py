"""Root conftest: load the shared hypothesis profile for tests/ and verification/.

Property tests run derandomized by default (the same examples on every run, so that CI is
reproducible); set ``HYPOTHESIS_EXPLORE=1`` to draw fresh random examples, e.g. with
``HYPOTHESIS_MAX_EXAMPLES=1000``, when changing a tolerance or a numerical routine (two
round-off bounds were found that way: see the ``@example`` pins in tests/analytic).
"""
import os

from hypothesis import HealthCheck, settings

settings.register_profile(
    "muddy",
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
    max_examples=int(os.environ.get("HYPOTHESIS_MAX_EXAMPLES", "40")),
    derandomize=not os.environ.get("HYPOTHESIS_EXPLORE"),
)
settings.load_profile("muddy")
