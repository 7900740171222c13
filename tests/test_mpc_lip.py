"""Table-cart model (eq. 7-10): exact discretisation and condensed ZMP prediction."""

from __future__ import annotations

import numpy as np
import scipy.linalg

from wpgen.mpc.lip import table_cart, zmp_prediction
from wpgen.params import GRAVITY


def test_discretisation_is_the_exact_zero_order_hold_of_eq_10() -> None:
    dt, height = 0.01, 0.52
    model = table_cart(dt, height)
    continuous = np.zeros((4, 4))
    continuous[0, 1] = continuous[1, 2] = 1.0  # A_ZMP of eq. 10, one axis
    continuous[2, 3] = 1.0  # B_ZMP (jerk input)
    exact = scipy.linalg.expm(continuous * dt)
    np.testing.assert_allclose(model.A, exact[:3, :3], atol=1e-15)
    np.testing.assert_allclose(model.B, exact[:3, 3], atol=1e-15)
    np.testing.assert_allclose(model.C, [1.0, 0.0, -height / GRAVITY])


def test_zmp_prediction_equals_the_rollout_of_the_model() -> None:
    model = table_cart(0.01, 0.52)
    horizon = 50
    pred = zmp_prediction(model, horizon)
    rng = np.random.default_rng(0)
    chi = rng.normal(size=(3, 2))
    jerk = rng.normal(size=(horizon, 2))
    predicted = pred.Px @ chi + pred.Pu @ jerk
    rolled = []
    for k in range(horizon):
        chi = model.step(chi, jerk[k])
        rolled.append(model.zmp(chi))
    np.testing.assert_allclose(predicted, np.array(rolled), atol=1e-12)


def test_zmp_of_a_resting_com_is_the_com() -> None:
    model = table_cart(0.01, 0.52)
    chi = np.array([[0.1, -0.2], [0.0, 0.0], [0.0, 0.0]])
    np.testing.assert_allclose(model.zmp(chi), [0.1, -0.2])
    chi[2] = [1.0, 0.0]  # accelerating forward pushes the ZMP backwards by z/g c''
    np.testing.assert_allclose(model.zmp(chi), [0.1 - 0.52 / GRAVITY, -0.2])
