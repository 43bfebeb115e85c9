"""Motion laws: the 3-4-5 law against its polynomial, coefficients, planning."""

import math

import numpy as np
import pytest
from reference import law345

import rrss


def test_law_names():
    assert rrss.LAW_NAMES == (
        "345",
        "4567",
        "cycloidal",
        "modified-sine",
        "modified-trapezoid",
        "constant-acceleration",
        "345-corrected",
    )
    for name in rrss.LAW_NAMES:
        law = rrss.Law(name)
        assert law.name == name
        assert eval(repr(law), {"Law": rrss.Law}) == law


@pytest.mark.parametrize("distance,a_max", [(0.025, 25.0), (0.3, 25.0), (1e-4, 0.5), (2.0, 400.0)])
def test_345_against_numpy_polynomial(distance, a_max):
    prof = rrss.Law("345").plan(distance, a_max=a_max)
    T = law345(0.0, distance, a_max)[0]
    assert prof.duration == pytest.approx(T, rel=1e-14)
    t = np.linspace(-0.1, 1.1, 2001) * T
    _, s, v, a, j = law345(t, distance, a_max)
    got = prof.evaluate(t)
    for g, ref, scale in zip(got, (s, v, a, j), (distance, distance / T, a_max, a_max / T)):
        assert g.shape == t.shape and g.dtype == np.float64
        np.testing.assert_allclose(g, ref, rtol=0, atol=1e-12 * scale)
    assert np.abs(got[2]).max() == pytest.approx(a_max, rel=1e-6)


def test_345_by_duration():
    prof = rrss.Law("345").plan(0.3, duration=0.2)
    t = np.linspace(0, 0.2, 101)
    s = 0.3 * (10 * (t / 0.2) ** 3 - 15 * (t / 0.2) ** 4 + 6 * (t / 0.2) ** 5)
    np.testing.assert_allclose(prof.evaluate(t)[0], s, atol=1e-15)
    assert prof.duration == 0.2 and prof.distance == 0.3 and prof.law == rrss.Law("345")


def test_coefficients_textbook():
    c = rrss.Law("345").coefficients()
    assert (c.cv, c.ca, c.cj) == pytest.approx((15 / 8, 10 / math.sqrt(3), 60), rel=1e-9)
    c = rrss.Law("cycloidal").coefficients()
    assert (c.cv, c.ca, c.cj) == pytest.approx((2, 2 * math.pi, 4 * math.pi**2), rel=1e-9)
    c = rrss.Law("modified-trapezoid").coefficients()
    assert c.ca == pytest.approx(8 * math.pi / (2 + math.pi), rel=1e-9) and c.cv == pytest.approx(2, rel=1e-9)
    c = rrss.Law("constant-acceleration").coefficients()
    assert c.ca == pytest.approx(4, rel=1e-9) and c.cj is None
    c = rrss.Law("345-corrected").coefficients()
    assert c.ca == pytest.approx(80 / (7 * math.sqrt(3) + 5), rel=1e-9)
    assert "cv=" in repr(c)


def test_duration_is_sqrt_ca_l_over_a():
    for name in rrss.LAW_NAMES:
        law = rrss.Law(name)
        prof = law.plan(0.025, a_max=25.0)
        assert prof.duration == pytest.approx(math.sqrt(law.coefficients().ca * 0.025 / 25.0), rel=1e-9)


def test_corrected_lambda1():
    default = rrss.Law("345-corrected")
    assert default.lambda1 == pytest.approx(2 * math.sqrt(3) / (7 * math.sqrt(3) + 5), rel=1e-12)
    assert rrss.Law("345").lambda1 is None
    pure = rrss.Law("345-corrected", lambda1=1.0).coefficients()
    assert pure.ca == pytest.approx(10 / math.sqrt(3), rel=1e-9)
    bang = rrss.Law("345-corrected", lambda1=0.0).coefficients()
    assert bang.ca == pytest.approx(4.0, rel=1e-9)
    assert rrss.Law("345-corrected").has_cruise and not rrss.Law("345").has_cruise


def test_velocity_limit_inserts_cruise():
    prof = rrss.Law("345-corrected").plan(0.3, a_max=25.0, v_max=1.0)
    v_peak, a_peak, _ = prof.peaks()
    assert v_peak == pytest.approx(1.0, rel=1e-9) and a_peak == pytest.approx(25.0, rel=1e-6)
    s, v, a, j = prof.evaluate(prof.duration)
    assert isinstance(s, float) and s == 0.3 and v == 0.0


def test_evaluate_keeps_shape_and_scalars():
    prof = rrss.Law("cycloidal").plan(0.1, a_max=10.0)
    t = np.linspace(0, prof.duration, 12).reshape(3, 4)
    s, v, a, j = prof.evaluate(t)
    assert s.shape == (3, 4)
    s0 = prof.evaluate(float(t[1, 2]))
    assert all(isinstance(x, float) for x in s0)
    assert s0[0] == s[1, 2]
    assert prof.evaluate([0.0, 1.0])[0].tolist() == [0.0, 0.1]


def test_zero_distance_is_a_rest():
    prof = rrss.Law("345").plan(0.0, a_max=1.0)
    assert prof.duration == 0.0
    assert prof.evaluate(np.array([0.0, 1.0]))[0].tolist() == [0.0, 0.0]
