"""``poiseuille-hb``'s wall repulsion (``wall_repulsion``): K_b = wall_stiffness u_max^2 at
20 across, proportional to dp with ``wall_stiffness_scaling = "dp"`` (so that the first row's
gap beyond dp/2 shrinks with dp; measured in the model guide, section 2), the same at every dp
with ``"fixed"``."""
import pytest

from verification.cases.poiseuille_hb import PoiseuilleParameters, wall_repulsion


@pytest.mark.parametrize("dp, scale", [(0.2, 2.0), (0.1, 1.0), (0.05, 0.5)])
def test_the_repulsion_is_proportional_to_dp_and_the_stiffness_at_20_across(dp, scale):
    params = PoiseuilleParameters(dp=dp, wall_stiffness=0.25)
    assert wall_repulsion(params, u_max=2.0) == pytest.approx(0.25 * 4.0 * scale, rel=1e-14)
    fixed = PoiseuilleParameters(dp=dp, wall_stiffness=0.25, wall_stiffness_scaling="fixed")
    assert wall_repulsion(fixed, u_max=2.0) == pytest.approx(1.0, rel=1e-14)


def test_a_bad_scaling_is_named():
    with pytest.raises(ValueError, match="wall_stiffness_scaling"):
        PoiseuilleParameters(wall_stiffness_scaling="sqrt")
