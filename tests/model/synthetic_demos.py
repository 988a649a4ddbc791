"""Synthetic demonstrations for the model tests: a known policy xi(kappa) along a fixed edge,
and draws from a known linear-Gaussian sub-model."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.model.basis import RBFBasis
from prosip.model.config import ModelConfig
from prosip.model.data import Y_COLUMNS
from prosip.model.em import Params

FloatArray = NDArray[np.float64]
Warp = Callable[[FloatArray], FloatArray]

FAST = ModelConfig(curvature="object", n_basis=5, mle_max_iter=40, map_max_iter=10, tol=1e-5)
"""Settings that train the small test tables in a fraction of a second."""


def edge_curvatures(s: FloatArray) -> FloatArray:
    """(n, 2) normalised principal curvatures along the training edge at arc length s: (n,)."""
    kappa1 = 0.5 + 0.4 * np.sin(2.0 * np.pi * s)
    kappa2 = 0.2 + 0.2 * s
    return np.stack([kappa1, kappa2], axis=1)


def policy(mean_curvature: FloatArray, series: int) -> FloatArray:
    """(n, 7) noise-free y = [d (m), q_vec, phi (rad)] of a series for the mean curvature (n,)."""
    m = mean_curvature
    return np.stack(
        [
            0.010 * np.sin(3.0 * m) + 0.004 * series,
            0.020 * m**2,
            0.005 - 0.004 * m,
            0.10 * m - 0.03 * series,
            0.05 * np.cos(2.0 * m),
            0.02 + 0.01 * series * m,
            0.6 + 0.5 * m,
        ],
        axis=1,
    )


def synthetic_frame(
    seed: int,
    trials_per_series: tuple[int, ...] = (3, 3),
    n_points: int = 120,
    warp: Warp | None = None,
) -> pd.DataFrame:
    """Feature table of trials along the same edge; xi follows ``policy`` plus a per-trial
    offset and per-sample noise.

    Samples are equally spaced in time; ``warp`` maps normalised time u to arc length s (the
    demonstrator's speed profile), default uniform speed. Each trial is drawn densely at
    uniform speed and then indexed at the warped positions, so that a warp only duplicates or
    thins the same samples.
    """
    rng = np.random.default_rng(seed)
    dense = 4 * n_points
    u = np.linspace(0.0, 1.0, n_points)
    rows = np.rint((u if warp is None else warp(u)) * (dense - 1)).astype(int)
    tables = []
    for k, n_trials in enumerate(trials_per_series):
        for j in range(n_trials):
            s = np.linspace(0.0, 1.0, dense)
            kappa = edge_curvatures(s)
            offset = rng.normal(0.0, [0.002] * 3 + [0.01] * 3 + [0.02])
            noise = rng.normal(0.0, [0.0005] * 3 + [0.002] * 3 + [0.005], (dense, 7))
            y = policy(kappa.mean(axis=1), k) + offset + noise
            table = pd.DataFrame(y[rows], columns=list(Y_COLUMNS))
            table.insert(0, "series", f"S{k + 1}")
            table.insert(1, "trial", f"T{j + 1}")
            table.insert(2, "sample", np.arange(n_points))
            table["s"] = s[rows]
            table["t"] = 4.0 * u
            table["part"], table["phase"] = 0, 0
            # the contact runs 0.3 m along x in the trial's 4 s
            table["eta_px"], table["eta_py"], table["eta_pz"] = 0.3 * s[rows], 0.0, 0.0
            table["eta_qw"], table["eta_qx"], table["eta_qy"], table["eta_qz"] = 1.0, 0.0, 0.0, 0.0
            table["kappa1"], table["kappa2"] = kappa[rows, 0], kappa[rows, 1]
            # the same edge in the tool scale: a sponge 3 x the normalisation's unit radius
            table["kappa1_tool"], table["kappa2_tool"] = 3 * kappa[rows, 0], 3 * kappa[rows, 1]
            table["object"] = "edge"
            tables.append(table)
    return pd.concat(tables, ignore_index=True)


def path_table(n_points: int = 50) -> pd.DataFrame:
    """A path table along the training edge (0.3 m along x): kappa1, kappa2, phi (noise-free
    policy), s, and the columns of a path table (identity contact frames, face 0, series S1)."""
    s = np.linspace(0.0, 1.0, n_points)
    kappa = edge_curvatures(s)
    phi = policy(kappa.mean(axis=1), 0)[:, -1]
    return pd.DataFrame(
        {
            "object": "edge",
            "path": "edge",
            "point": np.arange(n_points),
            "eta_px": 0.3 * s,
            "eta_py": 0.0,
            "eta_pz": 0.0,
            "eta_qw": 1.0,
            "eta_qx": 0.0,
            "eta_qy": 0.0,
            "eta_qz": 0.0,
            "face": 0,
            "bary_0": 1.0,
            "bary_1": 0.0,
            "bary_2": 0.0,
            "series": "S1",
            "kappa1": kappa[:, 0],
            "kappa2": kappa[:, 1],
            "kappa1_tool": 3 * kappa[:, 0],
            "kappa2_tool": 3 * kappa[:, 1],
            "phi": phi,
            "s": s,
        }
    )


def random_params(rng: np.random.Generator, basis: RBFBasis, scale: float = 0.01) -> Params:
    """A random sub-model: mu_z ~ N(0, scale^2), Sigma_z = scale^2 (A A^T / N_z + 0.1 I)."""
    n_latent = basis.n_latent
    a = rng.normal(size=(n_latent, n_latent))
    sigma_z = scale**2 * (a @ a.T / n_latent + 0.1 * np.eye(n_latent))
    sigma_y = (scale * rng.uniform(0.05, 0.2, basis.n_outputs)) ** 2
    return Params(mu_z=scale * rng.normal(size=n_latent), sigma_z=sigma_z, sigma_y=sigma_y)


def uniform_basis(n_basis: int, width: float = 0.15) -> RBFBasis:
    """7 output dimensions with RBFs evenly over 0..1 of one feature."""
    centres = np.broadcast_to(np.linspace(0.0, 1.0, n_basis)[:, None], (7, n_basis, 1)).copy()
    return RBFBasis(centres=centres, widths=np.full_like(centres, width))


def draw_trials(
    rng: np.random.Generator, basis: RBFBasis, params: Params, n_trials: int, n_points: int
) -> tuple[FloatArray, FloatArray, NDArray[np.intp]]:
    """Trials drawn from the linear-Gaussian model: features x (n, 1) uniform on 0..1,
    observations y (n, 7), trial starts (J,)."""
    x = rng.uniform(0.0, 1.0, (n_trials * n_points, 1))
    z = rng.multivariate_normal(params.mu_z, params.sigma_z, n_trials)
    bases = basis.matrices(x)
    trial = np.repeat(np.arange(n_trials), n_points)
    clean = np.einsum("dng,ndg->nd", bases, z[trial].reshape(len(x), basis.n_outputs, -1))
    y = clean + rng.normal(size=clean.shape) * np.sqrt(params.sigma_y)
    return x, y, np.arange(n_trials) * n_points
