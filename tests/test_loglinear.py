"""The model's math on toy problems: the gradient is right and training learns."""

import numpy as np
import pytest
import scipy.sparse as sp

from frameplan.nlp.loglinear import TrainingData, objective, pair_probabilities, train


def toy(seed=0, n=12, d=9):
    rng = np.random.default_rng(seed)
    sizes = rng.integers(1, 5, size=n)
    offsets = np.concatenate([[0], np.cumsum(sizes)])
    X = sp.random(int(offsets[-1]), d, density=0.4, random_state=seed, format="csr")
    gold = np.zeros(offsets[-1], dtype=bool)
    for j in range(n):  # one or two gold rows per example (the latent LU)
        rows = np.arange(offsets[j], offsets[j + 1])
        gold[rng.choice(rows, size=min(len(rows), rng.integers(1, 3)), replace=False)] = True
    return TrainingData(X, offsets, gold, rng.uniform(0.5, 2.0, size=n)), d


def test_gradient_matches_finite_differences():
    data, d = toy()
    theta = np.random.default_rng(1).normal(size=d)
    _, grad = objective(theta, data, l2=0.3)
    eps = 1e-6
    numeric = np.array([
        (objective(theta + eps * e, data, 0.3)[0] - objective(theta - eps * e, data, 0.3)[0])
        / (2 * eps) for e in np.eye(d)])
    np.testing.assert_allclose(grad, numeric, rtol=1e-5, atol=1e-7)


def test_loss_is_log_of_gold_mass():
    # one example, two pairs, gold is the first: loss = -log p(gold) at theta = 0
    X = sp.csr_matrix(np.array([[1.0, 0.0], [0.0, 1.0]]))
    data = TrainingData(X, np.array([0, 2]), np.array([True, False]), np.array([1.0]))
    loss, _ = objective(np.zeros(2), data, l2=0.0)
    assert loss == pytest.approx(np.log(2.0))


def test_training_separates_a_learnable_problem():
    # feature 0 fires on the gold pair, feature 1 on the other: training must prefer gold
    n = 50
    rows = np.vstack([[[1.0, 0.0], [0.0, 1.0]] for _ in range(n)]).reshape(-1, 2)
    data = TrainingData(sp.csr_matrix(rows), np.arange(0, 2 * n + 1, 2),
                        np.tile([True, False], n), np.ones(n))
    theta = train(data, 2, l2=0.1)
    assert theta[0] > theta[1]
    p = pair_probabilities(theta, np.array([[0], [1]]))
    assert p[0] > 0.9 and p.sum() == pytest.approx(1.0)


def test_inconsistent_data_is_refused():
    X = sp.csr_matrix(np.ones((2, 1)))
    with pytest.raises(ValueError, match="gold"):
        TrainingData(X, np.array([0, 2]), np.array([False, False]), np.array([1.0]))
