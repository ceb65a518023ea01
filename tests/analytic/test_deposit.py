"""Static deposit front (Coussot, Proust & Ancey 1996): its ODE, limits, an independent closed form."""
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import special

from analytic import (
    HerschelBulkley,
    arrest_depth,
    deposit_dimensionless_thickness,
    deposit_front_profile,
    slope_from_percent,
)

G = 9.81
MATERIAL_A = HerschelBulkley(tau_c=19.0, K=3.5, n=1.0 / 3.0)
RHO_A = 1410.0


@given(X=st.floats(1e-6, 30.0))
def test_dimensionless_thickness_matches_lambert_w(X):
    """Independent closed form: H = 1 + W0(-exp(-(1 + X))) solves X = -H - ln(1 - H)."""
    lambert = 1.0 + special.lambertw(-math.exp(-(1.0 + X)), 0).real
    # lambertw loses accuracy near its branch point -1/e (X -> 0) roughly like
    # 1e-16 / sqrt(X); 1e-7 relative covers X >= 1e-6 with margin
    assert deposit_dimensionless_thickness(X) == pytest.approx(lambert, rel=1e-7)


def test_dimensionless_thickness_limits():
    X = np.array([0.0, 1e-30, 1e-12, 50.0])
    H = deposit_dimensionless_thickness(X)
    assert H[0] == 0.0
    # tip: H = sqrt(2X) (1 - sqrt(2X)/3 + ...); at these X the correction is < 1e-6
    np.testing.assert_allclose(H[1:3], np.sqrt(2 * X[1:3]), rtol=1e-6)
    assert H[3] == pytest.approx(1.0 - math.exp(-51.0), rel=1e-15)  # far upslope H -> 1


@given(slope=st.floats(0.02, 1.2), rho=st.floats(800.0, 3000.0), tau_c=st.floats(1e-2, 1e3),
       X=st.floats(1e-3, 20.0))
def test_profile_satisfies_yield_balance_ode(slope, rho, tau_c, X):
    """rho g h (sin(theta) + cos(theta) dh/dx) = tau_c along the deposit."""
    rheology = HerschelBulkley(tau_c, 1.0, 0.5)  # K and n play no role at rest
    x = X * tau_c * math.cos(slope) / (rho * G * math.sin(slope) ** 2)
    dx = 1e-5 * x
    profile = lambda xx: deposit_front_profile(xx, slope=slope, rho=rho, rheology=rheology)
    h = profile(x)
    dh_dx = (profile(x + dx) - profile(x - dx)) / (2 * dx)
    balance = rho * G * h * (math.sin(slope) + math.cos(slope) * dh_dx)
    # central difference with dx = 1e-5 x: truncation ~ (dx/x)^2 |h'''| x^2/h' ~ 1e-10 and
    # round-off ~ 1e-16 h / dx ~ 1e-11 relative; near H -> 1, dh/dx -> 0 and the
    # difference loses digits, so 1e-6 of tau_c is the tolerance
    assert balance == pytest.approx(tau_c, rel=1e-6)


def test_material_a_shape_matches_notes():
    """Model guide, 'Sources' 3: length scale 31.8 mm for material A on 21 %; h = 0.9 h_c
    4.5 cm behind the tip."""
    slope = slope_from_percent(21.0)
    h_c = arrest_depth(slope=slope, rho=RHO_A, rheology=MATERIAL_A)
    length_scale = MATERIAL_A.tau_c * math.cos(slope) / (RHO_A * G * math.sin(slope) ** 2)
    assert length_scale == pytest.approx(31.8e-3, abs=0.05e-3)
    X_09 = -0.9 - math.log(0.1)  # X where H = 0.9
    x_09 = X_09 * length_scale
    assert x_09 == pytest.approx(0.045, abs=0.0005)
    assert deposit_front_profile(x_09, slope=slope, rho=RHO_A, rheology=MATERIAL_A) == pytest.approx(0.9 * h_c, rel=1e-12)
    far = deposit_front_profile(1.0, slope=slope, rho=RHO_A, rheology=MATERIAL_A)
    assert far == pytest.approx(h_c, rel=1e-12) and far <= h_c


def test_horizontal_bed_limit_and_continuity_in_slope():
    x = np.linspace(0.0, 0.2, 21)
    flat = deposit_front_profile(x, slope=0.0, rho=RHO_A, rheology=MATERIAL_A)
    np.testing.assert_allclose(flat, np.sqrt(2 * 19.0 * x / (RHO_A * G)), rtol=1e-15)
    # a very gentle slope is close to the horizontal shape over a short distance:
    # there X << 1, H ~ sqrt(2X)(1 - sqrt(2X)/3), relative gap ~ sqrt(2X)/3 < 1e-3
    gentle = deposit_front_profile(x, slope=1e-5, rho=RHO_A, rheology=MATERIAL_A)
    np.testing.assert_allclose(gentle[1:], flat[1:], rtol=1e-3)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(x=-0.1, slope=0.2, rho=1000.0, rheology=MATERIAL_A), "x"),
        (dict(x=0.1, slope=-0.2, rho=1000.0, rheology=MATERIAL_A), "slope"),
        (dict(x=0.1, slope=0.2, rho=0.0, rheology=MATERIAL_A), "rho"),
        (dict(x=0.1, slope=0.2, rho=1000.0, rheology=HerschelBulkley(0.0, 1.0, 1.0)), "tau_c"),
    ],
)
def test_invalid_arguments_raise_value_error_naming_field(kwargs, field):
    x = kwargs.pop("x")
    with pytest.raises(ValueError, match=field):
        deposit_front_profile(x, **kwargs)
