"""Physical consistency of inertial parameters, by hand-computed bodies."""

import numpy as np

from drakeloop.effects.inertial import PseudoInertia


def _Parameters(mass, com, inertia_about_origin):
    I = inertia_about_origin
    return np.array([mass, *(mass * np.asarray(com)), I[0, 0], I[0, 1], I[1, 1],
                     I[0, 2], I[1, 2], I[2, 2]])


def test_a_box_is_physical_and_its_pseudo_inertia_holds_its_second_moments():
    """A 2 kg box 0.3 × 0.2 × 0.1 m centred at the origin: ∫x² dm = m·a²/12."""
    m, (a, b, c) = 2.0, (0.3, 0.2, 0.1)
    inertia = m / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
    J = PseudoInertia(_Parameters(m, [0, 0, 0], inertia))
    np.testing.assert_allclose(np.diag(J)[:3], m / 12 * np.array([a * a, b * b, c * c]))
    assert J[3, 3] == m
    assert np.min(np.linalg.eigvalsh(J)) > 0


def test_inertia_breaking_the_triangle_inequality_is_not_physical():
    """Izz > Ixx + Iyy: no distribution of mass has it (∫z² dm would be < 0)."""
    J = PseudoInertia(_Parameters(1.0, [0, 0, 0], np.diag([0.01, 0.01, 0.03])))
    assert np.min(np.linalg.eigvalsh(J)) < 0


def test_a_centre_of_mass_beyond_the_mass_distribution_is_not_physical():
    """A point mass at 0.2 m has ∫x² dm = m·0.04; less than that with the same
    first moment is impossible (the Schur complement of m goes negative)."""
    m, x = 1.0, 0.2
    point = m * x * x * np.diag([0.0, 1.0, 1.0])  # about the origin
    assert np.min(np.linalg.eigvalsh(PseudoInertia(_Parameters(m, [x, 0, 0], point)))) \
        > -1e-12
    less = 0.5 * point
    assert np.min(np.linalg.eigvalsh(PseudoInertia(_Parameters(m, [x, 0, 0], less)))) < 0
