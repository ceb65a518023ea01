"""The deposit measures of ``deposit-slope`` / ``deposit-slump`` on inputs with known answers.

* ``creep_shear_rate``: the root gamma* of (tau_c + K gamma^n)(1 - exp(-B gamma)) = tau_c;
  checked by substitution (1e-10 relative) and against its large-B limit: with
  B gamma* >> 1 the root solves K gamma^n = tau_c exp(-B gamma) (the exponential tail
  balances the power-law term), which we check by substitution too.
* ``deposit_body``: the median thickness between the 90 % and 10 % volume fronts of a
  trapezoid (ramps over 10 % of its length at each end) is its plateau height exactly.
"""
import math

import numpy as np
import pytest

from analytic import HerschelBulkley
from verification.cases.deposit_slope import creep_shear_rate, deposit_body


@pytest.mark.parametrize("tau_c, K, n, B", [(19.0, 3.5, 1 / 3, 10.0), (60.0, 3.5, 1 / 3, 10.0),
                                            (0.3, 0.5, 0.5, 10.0), (19.0, 3.5, 1 / 3, 1e4)])
def test_creep_shear_rate_is_the_root_at_the_yield_stress(tau_c, K, n, B):
    law = HerschelBulkley(tau_c=tau_c, K=K, n=n)
    rate = creep_shear_rate(law, B)
    stress = (tau_c + K * rate ** n) * -math.expm1(-B * rate)
    assert stress == pytest.approx(tau_c, rel=1e-10)
    assert rate > 0.0
    if B * rate > 20.0:   # large-B limit: K gamma^n = tau_c exp(-B gamma) to O(exp(-B gamma))
        assert K * rate ** n == pytest.approx(tau_c * math.exp(-B * rate), rel=1e-6)


def test_creep_shear_rate_decreases_with_B():
    law = HerschelBulkley(tau_c=19.0, K=3.5, n=1 / 3)
    rates = [creep_shear_rate(law, B) for B in (1.0, 10.0, 100.0, 1000.0)]
    assert all(a > b for a, b in zip(rates, rates[1:]))


def test_deposit_body_of_a_trapezoid_is_its_plateau():
    width = 0.001
    centres = (np.arange(1000) + 0.5) * width            # a 1 m deposit
    plateau = 0.02
    thickness = plateau * np.clip(np.minimum(centres, 1.0 - centres) / 0.1, 0.0, 1.0)
    body, rear, tip = deposit_body(centres, thickness, width)
    assert body == pytest.approx(plateau, rel=1e-12)
    # the 90 % / 10 % volume fronts lie on the plateau, symmetric about the middle
    assert 0.1 < rear < tip < 0.9 and rear + tip == pytest.approx(1.0, abs=2 * width)
