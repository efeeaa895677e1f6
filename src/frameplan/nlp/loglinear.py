"""The conditional log-linear model over (frame, lexical unit) pairs, with the LU latent.

For a target with candidate pairs c = (f, l), p(c | x) ∝ exp(θ · Φ(c, x)); the frame's
probability sums over its LUs, p(f | x) = Σ_l p(f, l | x), and training maximises
Σ_j w_j log Σ_{l ∈ L_{f_j}} p(f_j, l | x_j) − (λ/2)‖θ‖² with L-BFGS.

Φ is hashed: every feature is an index into θ. The data for training is one sparse matrix
whose rows are the candidate pairs of all examples, grouped by example (``offsets``).
This module is pure numpy/scipy; it knows nothing of spaCy or FrameNet.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # scipy.sparse is only a type here; importing it takes 0.2 s
    import scipy.sparse as sp

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class TrainingData:
    """Candidate rows of all examples: ``X[offsets[j]:offsets[j+1]]`` are example j's pairs."""

    X: sp.csr_matrix
    offsets: np.ndarray  # int64, length n_examples + 1
    gold: np.ndarray  # bool per row: the pair has the gold frame
    weights: np.ndarray  # float per example

    def __post_init__(self) -> None:
        n = len(self.offsets) - 1
        if self.X.shape[0] != self.offsets[-1] or len(self.gold) != self.X.shape[0]:
            raise ValueError("rows of X, gold and offsets disagree")
        if len(self.weights) != n:
            raise ValueError("one weight per example is needed")
        if n and np.any(np.diff(self.offsets) <= 0):
            raise ValueError("every example needs at least one candidate row")
        has_gold = np.add.reduceat(self.gold.astype(np.int64), self.offsets[:-1]) > 0
        if n and not has_gold.all():
            raise ValueError("every example needs a gold candidate row")


def _segment_logsumexp(scores: np.ndarray, starts: np.ndarray) -> np.ndarray:
    peak = np.maximum.reduceat(scores, starts)
    lengths = np.diff(np.append(starts, len(scores)))
    shifted = np.exp(scores - np.repeat(peak, lengths))
    return peak + np.log(np.add.reduceat(shifted, starts))


def objective(theta: np.ndarray, data: TrainingData, l2: float) -> tuple[float, np.ndarray]:
    """Negative weighted conditional log-likelihood plus L2, and its gradient."""
    starts = data.offsets[:-1]
    lengths = np.diff(data.offsets)
    scores = data.X @ theta
    log_z = _segment_logsumexp(scores, starts)
    masked = np.where(data.gold, scores, -np.inf)
    log_gold = _segment_logsumexp(masked, starts)
    loss = float(np.dot(data.weights, log_z - log_gold)) + 0.5 * l2 * float(theta @ theta)
    p = np.exp(scores - np.repeat(log_z, lengths))
    q = np.where(data.gold, np.exp(masked - np.repeat(log_gold, lengths)), 0.0)
    residual = (p - q) * np.repeat(data.weights, lengths)
    grad = data.X.T @ residual + l2 * theta
    return loss, grad


def train(data: TrainingData, n_features: int, *, l2: float = 1.0, max_iter: int = 300,
          tolerance: float = 1e-5,
          callback: Callable[[int, float], None] | None = None) -> np.ndarray:
    """θ maximising the regularised conditional log-likelihood (L-BFGS)."""
    import scipy.optimize  # here, not at the top: importing it takes half a second

    theta0 = np.zeros(n_features, dtype=np.float64)
    state = {"it": 0, "loss": float("nan")}

    def fun(theta):
        loss, grad = objective(theta, data, l2)
        state["loss"] = loss
        return loss, grad

    def on_iteration(_xk):
        state["it"] += 1
        if callback is not None:
            callback(state["it"], state["loss"])

    result = scipy.optimize.minimize(fun, theta0, jac=True, method="L-BFGS-B",
                                     callback=on_iteration,
                                     options={"maxiter": max_iter, "maxcor": 20,
                                              "ftol": tolerance})
    log.info("L-BFGS: %s after %d iterations, loss %.4f", result.message, result.nit, result.fun)
    return result.x


def pair_probabilities(theta: np.ndarray, rows: np.ndarray,
                       values: np.ndarray | None = None) -> np.ndarray:
    """p(f, l | x) for the candidate pairs of one target.

    ``rows`` (pairs, features) holds feature indices, ``values`` their values (1 if None).
    """
    weights = theta[rows]
    scores = (weights * values).sum(axis=1) if values is not None else weights.sum(axis=1)
    scores = scores - scores.max()
    p = np.exp(scores)
    return p / p.sum()
