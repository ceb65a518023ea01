"""Root conftest: load the shared hypothesis profile for tests/ and verification/."""
import os

from hypothesis import HealthCheck, settings

settings.register_profile(
    "muddy",
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
    max_examples=int(os.environ.get("HYPOTHESIS_MAX_EXAMPLES", "40")),
)
settings.load_profile("muddy")
