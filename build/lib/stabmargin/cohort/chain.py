"""Planar open chains with absolute joint angles, batched over trials.

Every point of interest (a body's centre of mass, a constraint point) is written as

    r = offset + sum_j A_j exp(i q_j),   horizontal = Im(r), vertical = Re(r),

with complex amplitudes ``A_j`` (length and angular offset of the link from the chain's base),
so that an angle of 0 points straight up and a positive angle tilts toward the positive
horizontal axis (forward in the sagittal plane, left in the frontal plane). Mass matrix,
velocity-product and gravity terms follow exactly from this form (Lagrange's equations of a
system of point masses plus planar rotational inertias); no matrix is typed by hand.

Shapes: ``B`` trials, ``nb`` bodies, ``n`` generalised coordinates.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

GRAVITY_MPS2 = 9.81


@dataclass
class Chain:
    """Mass properties of a batch of planar chains.

    Attributes
    ----------
    mass_kg : (B, nb) body masses.
    inertia_kgm2 : (B, nb) moments of inertia about each body's CoM (0 for point masses).
    amp : (B, nb, n) complex amplitudes of each body's CoM (m).
    rot : (nb, n) 0/1 matrix: body b rotates with coordinate j.
    """

    mass_kg: np.ndarray
    inertia_kgm2: np.ndarray
    amp: np.ndarray
    rot: np.ndarray

    @property
    def n(self) -> int:
        return self.amp.shape[-1]

    def phasors(self, q: np.ndarray) -> np.ndarray:
        """A_bj exp(i q_j), shape (B, nb, n)."""
        return self.amp * np.exp(1j * q)[:, None, :]

    def com_positions(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Horizontal and vertical CoM position of each body relative to the base, (B, nb) each."""
        z = self.phasors(q).sum(axis=-1)
        return z.imag, z.real

    def mass_matrix(self, q: np.ndarray, z: np.ndarray | None = None) -> np.ndarray:
        """Generalised mass matrix M(q), shape (B, n, n)."""
        z = self.phasors(q) if z is None else z
        m = self.mass_kg[:, :, None]
        jh, jv = z.real, -z.imag
        mm = np.einsum("bij,bik->bjk", m * jh, jh) + np.einsum("bij,bik->bjk", m * jv, jv)
        return mm + np.einsum("bi,ij,ik->bjk", self.inertia_kgm2, self.rot, self.rot)

    def bias_forces(self, q: np.ndarray, qd: np.ndarray, base_accel: np.ndarray,
                    z: np.ndarray | None = None) -> np.ndarray:
        """Generalised forces of gravity, base acceleration and velocity products, (B, n).

        The equations of motion are ``M(q) q̈ = bias_forces + Q + J_cᵀ λ``; ``base_accel`` (B,)
        is the horizontal acceleration of the chain's base (the platform), which acts on every
        body as a pseudo-force −m·a in the base frame.
        """
        z = self.phasors(q) if z is None else z
        qd2 = (qd ** 2)[:, None, :]
        acc_h = -(z.imag * qd2).sum(axis=-1)   # centripetal part of each body's acceleration
        acc_v = -(z.real * qd2).sum(axis=-1)
        f_h = self.mass_kg * (-base_accel[:, None] - acc_h)
        f_v = self.mass_kg * (-GRAVITY_MPS2 - acc_v)
        return np.einsum("bij,bi->bj", z.real, f_h) + np.einsum("bij,bi->bj", -z.imag, f_v)

    def energy(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Kinetic plus gravitational potential energy (J), shape (B,)."""
        mm = self.mass_matrix(q)
        kinetic = 0.5 * np.einsum("bj,bjk,bk->b", qd, mm, qd)
        _, vert = self.com_positions(q)
        return kinetic + GRAVITY_MPS2 * (self.mass_kg * vert).sum(axis=-1)

    def com(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Whole-chain CoM (horizontal, vertical) relative to the base, each (B,)."""
        h, v = self.com_positions(q)
        total = self.mass_kg.sum(axis=-1)
        return (self.mass_kg * h).sum(-1) / total, (self.mass_kg * v).sum(-1) / total


def point(amp: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Horizontal and vertical position of a chain point with amplitudes ``amp`` (B, n)."""
    z = (amp * np.exp(1j * q)).sum(axis=-1)
    return z.imag, z.real


def point_jacobian(amp: np.ndarray, q: np.ndarray, qd: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Jacobian (B, 2, n) of a chain point and the velocity-product term J̇ q̇ (B, 2)."""
    z = amp * np.exp(1j * q)
    jac = np.stack([z.real, -z.imag], axis=1)
    jdot_qd = -np.stack([(z.imag * qd ** 2).sum(-1), (z.real * qd ** 2).sum(-1)], axis=1)
    return jac, jdot_qd


def accelerations(mm: np.ndarray, rhs: np.ndarray, jac: np.ndarray | None = None,
                  gamma: np.ndarray | None = None, active: np.ndarray | None = None
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Solve ``M q̈ = rhs + Jᵀλ`` with ``J q̈ = γ`` where ``active`` (B,) is True.

    Rows where the constraint is inactive get λ = 0. Returns q̈ (B, n) and λ (B, m)
    (zeros of shape (B, 0) without constraint).
    """
    b, n = rhs.shape
    if jac is None:
        return np.linalg.solve(mm, rhs[..., None])[..., 0], np.zeros((b, 0))
    m = jac.shape[1]
    on = active.astype(float)[:, None, None]
    kkt = np.zeros((b, n + m, n + m))
    kkt[:, :n, :n] = mm
    kkt[:, :n, n:] = -np.transpose(jac, (0, 2, 1)) * on
    kkt[:, n:, :n] = jac * on
    kkt[:, n:, n:] = np.eye(m)[None] * (1.0 - on)
    vec = np.concatenate([rhs, gamma * on[:, :, 0]], axis=1)
    sol = np.linalg.solve(kkt, vec[..., None])[..., 0]
    return sol[:, :n], sol[:, n:]


def com_velocity(chain: Chain, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Whole-chain CoM velocity (horizontal, vertical) relative to the base, each (B,)."""
    z = chain.phasors(q)
    w = chain.mass_kg[:, :, None] / chain.mass_kg.sum(-1)[:, None, None]
    vel = (w * z * 1j * qd[:, None, :]).sum(axis=(1, 2))
    return vel.imag, vel.real


def rk4_step(deriv, q: np.ndarray, qd: np.ndarray, dt: float):
    """One classical Runge–Kutta step of q̈ = deriv(q, q̇); returns q, q̇ and the first-stage
    extra output of ``deriv`` (e.g. constraint forces)."""
    a1, extra = deriv(q, qd)
    k2q = qd + 0.5 * dt * a1
    a2, _ = deriv(q + 0.5 * dt * qd, k2q)
    k3q = qd + 0.5 * dt * a2
    a3, _ = deriv(q + 0.5 * dt * k2q, k3q)
    k4q = qd + dt * a3
    a4, _ = deriv(q + dt * k3q, k4q)
    q_new = q + dt / 6.0 * (qd + 2 * k2q + 2 * k3q + k4q)
    qd_new = qd + dt / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4)
    return q_new, qd_new, extra
