"""evaluate_wrenches against wrench sets whose hull is known in closed form."""
import math

import numpy as np
import pytest

import tactigrasp as tg


def cross_polytope():
    """+-e_i in 6-D: the hull's facets are at 1/sqrt(6) from the origin, volume 2^6 / 6!."""
    return np.vstack([np.eye(6), -np.eye(6)])


def test_cross_polytope():
    q = tg.evaluate_wrenches(cross_polytope())
    assert q.status == "ok"
    assert q.epsilon == pytest.approx(1 / math.sqrt(6), rel=1e-12)
    assert q.volume == pytest.approx(2**6 / math.factorial(6), rel=1e-12)
    assert q.facets == 2**6
    assert q.points == 12


def test_scaled_and_epsilon_only():
    q = tg.evaluate_wrenches(2.0 * cross_polytope(), epsilon_only=True)
    assert q.epsilon == pytest.approx(2 / math.sqrt(6), rel=1e-12)
    assert q.volume is None


def test_not_force_closure():
    # Only the positive half: the origin is a vertex of the hull, not inside.
    q = tg.evaluate_wrenches(np.vstack([np.eye(6), np.ones((1, 6))]))
    assert q.status == "not_force_closure"
    assert q.epsilon == 0


def test_lower_dimensional():
    w = cross_polytope()
    w[:, 5] = 0
    assert tg.evaluate_wrenches(w).status == "lower_dimensional"


def test_lists_and_fortran_order_are_accepted():
    w = cross_polytope()
    assert tg.evaluate_wrenches(w.tolist()).epsilon == tg.evaluate_wrenches(np.asfortranarray(w)).epsilon
