"""Natural frequencies and mode shapes of the linearized models.

Undamped: the generalized eigenproblem K phi = omega^2 M phi (scipy ``eigh``). Damped: the
eigenvalues of the first-order form of M x'' + C x' + K x = 0, taken as pairs (lambda_a,
lambda_b): omega_n = sqrt(lambda_a lambda_b), zeta = -(lambda_a + lambda_b) / (2 omega_n), damped
frequency omega_n sqrt(1 - zeta^2) (0 when overdamped). An underdamped pair is complex
conjugate; the real eigenvalues of overdamped modes are paired in order of magnitude.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from exudyn_models.model.compositions import ChainModel
from exudyn_models.model.linearization import LinearSystem, tangent_matrices
from exudyn_models.model.parameters import PAPER_DEFAULTS
from exudyn_models.model.registry import build_model


@dataclass(frozen=True)
class Modes:
    """Modal data, ascending in undamped frequency.

    ``shapes[:, i]`` is mode i, scaled so its largest component is +1.
    """

    mass_names: list
    frequencies_hz: np.ndarray
    shapes: np.ndarray
    damped_frequencies_hz: np.ndarray
    damping_ratios: np.ndarray

    masses_kg: np.ndarray

    def dominant_mass(self) -> list[str]:
        """Name of the mass with the largest kinetic-energy share m phi^2 in each mode."""
        energy = self.masses_kg[:, None] * self.shapes**2
        return [self.mass_names[int(i)] for i in np.argmax(energy, axis=0)]


def undamped_modes(system: LinearSystem) -> tuple[np.ndarray, np.ndarray]:
    """(frequencies [Hz], shapes) from K phi = omega^2 M phi."""
    w2, phi = sla.eigh(system.K, system.M)
    phi = phi / phi[np.argmax(np.abs(phi), axis=0), np.arange(phi.shape[1])]
    return np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi), phi


def damped_eigenvalues(system: LinearSystem) -> np.ndarray:
    """All 2n eigenvalues [1/s] of the first-order form of M x'' + C x' + K x = 0."""
    n = system.M.shape[0]
    Minv = np.linalg.inv(system.M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ system.K, -Minv @ system.C]])
    return np.linalg.eigvals(A)


def modal_damping(eigenvalues: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(omega_n [rad/s], zeta, damped frequency [Hz]) per mode, ascending in omega_n."""
    lam = np.asarray(eigenvalues)
    is_real = np.abs(lam.imag) <= 1e-9 * np.abs(lam)
    upper = lam[~is_real & (lam.imag > 0)]
    pairs = [(z, np.conj(z)) for z in upper]
    real = np.sort(np.abs(lam[is_real].real))
    pairs += [(-real[i], -real[i + 1]) for i in range(0, len(real) - 1, 2)]
    omega_n = np.array([np.sqrt((a * b).real) for a, b in pairs])
    zeta = np.array([-(a + b).real / (2 * w) for (a, b), w in zip(pairs, omega_n)])
    order = np.argsort(omega_n)
    omega_n, zeta = omega_n[order], zeta[order]
    damped_hz = omega_n * np.sqrt(np.clip(1 - zeta**2, 0, None)) / (2 * np.pi)
    return omega_n, zeta, damped_hz


def modes(model: ChainModel, calibration: str = "tangent") -> Modes:
    """Undamped and damped modes of the model linearized at static equilibrium."""
    system = tangent_matrices(model, calibration)
    f, phi = undamped_modes(system)
    _, zeta, damped_hz = modal_damping(damped_eigenvalues(system))
    return Modes(system.mass_names, f, phi, damped_hz, zeta, np.diag(system.M))


def natural_frequencies_versus(parameter: str, values, model_name: str = "coupled",
                               calibration: str = "tangent", base=None) -> np.ndarray:
    """Undamped natural frequencies [Hz] (values x modes) as one parameter varies (Fig. 2).

    Each value gives a new static equilibrium and a new tangent; ``base`` is the parameter set
    the others come from (paper defaults if None).
    """
    base = PAPER_DEFAULTS if base is None else base
    return np.array([modes(build_model(model_name, base.replace(**{parameter: float(v)})), calibration).frequencies_hz
                     for v in values])
