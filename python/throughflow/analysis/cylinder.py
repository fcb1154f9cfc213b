"""Flow past a circular cylinder: the figures of paper section 6.2 from particle data.

All functions take plain arrays (positions, velocities, pressures of the fluid particles)
so they can be tested on analytic fields. Angles: ``theta`` is measured from the front
stagnation point (the upstream side, flow along +x), so the surface point at ``theta`` on
the upper half is ``(-R cos theta, R sin theta)``; the separation angle is reported, as the
reference does, from the rear.

Interpolation to a point is first-order moving least squares (MLS): a weighted least-squares
fit of ``f(x) ~ a + b . (x - x0)`` over the fluid particles within ``2 h`` of ``x0``, weights
the cubic spline, so a linear field is reproduced exactly even with the one-sided support
next to the wall (the surface pressure is "first-order interpolation of fluid pressure at
the surface", issue 5). ``order=2`` adds the quadratic terms, so a quadratic field is
reproduced too (the pressure's curvature normal to the wall), at the price of weights that
amplify a particle-scale scatter about twice as much.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy.spatial import cKDTree

FloatArray = np.ndarray


def cubic_spline_2d(r: FloatArray, h: float) -> FloatArray:
    """The 2D cubic spline W(r, h) (support 2h), the core's kernel."""
    q = np.asarray(r) / h
    sigma = 10.0 / (7.0 * math.pi * h * h)
    w = np.where(q < 1.0, 1.0 - 1.5 * q**2 + 0.75 * q**3,
                 np.where(q < 2.0, 0.25 * (2.0 - q) ** 3, 0.0))
    return sigma * w


class PointInterpolator:
    """MLS of ``order`` 1 (linear) or 2 (quadratic) from scattered particles to query
    points in 2D, with an optional periodic ``y`` (minimum image).

    Build once per particle set (``positions`` (N, 2)); ``__call__(queries, values)``
    returns the fitted values at ``queries`` (M, 2) for ``values`` (N,) or (N, k). A point
    with fewer neighbours than the basis has terms (3 linear, 6 quadratic), or a singular
    moment matrix, gets NaN.
    """

    def __init__(self, positions: FloatArray, h: float,
                 periodic_y: tuple[float, float] | None = None, order: int = 1):
        if order not in (1, 2):
            raise ValueError(f"MLS order must be 1 or 2, not {order!r}")
        self.positions = np.asarray(positions, dtype=float)
        self.h = float(h)
        self.order = order
        self.periodic_y = periodic_y
        data = self.positions.copy()
        boxsize = None
        if periodic_y is not None:
            y_min, y_max = periodic_y
            width = y_max - y_min
            data[:, 1] = np.mod(data[:, 1] - y_min, width)
            # cKDTree needs a box on every axis: x gets one wide enough never to wrap.
            span = data[:, 0].max() - data[:, 0].min()
            self._x_shift = data[:, 0].min()
            data[:, 0] -= self._x_shift
            boxsize = [3.0 * span + 10.0 * h, width]
        else:
            self._x_shift = 0.0
        self._tree = cKDTree(data, boxsize=boxsize)

    def _displacement(self, query: FloatArray, index: np.ndarray) -> FloatArray:
        d = self.positions[index] - query
        if self.periodic_y is not None:
            width = self.periodic_y[1] - self.periodic_y[0]
            d[:, 1] -= width * np.round(d[:, 1] / width)
        return d

    def _tree_point(self, query: FloatArray) -> FloatArray:
        q = np.array(query, dtype=float)
        if self.periodic_y is not None:
            y_min, y_max = self.periodic_y
            q[1] = np.mod(q[1] - y_min, y_max - y_min)
            q[0] -= self._x_shift
        return q

    def weights(self, query: FloatArray) -> tuple[np.ndarray, FloatArray]:
        """(neighbour indices, MLS weights) at one query point: the fitted value is
        ``weights @ values[indices]``; empty arrays when the fit is impossible."""
        index = np.asarray(self._tree.query_ball_point(self._tree_point(query), 2.0 * self.h),
                           dtype=int)
        terms = 3 if self.order == 1 else 6
        if index.size < terms:
            return np.empty(0, int), np.empty(0)
        d = self._displacement(np.asarray(query, dtype=float), index)
        w = cubic_spline_2d(np.hypot(d[:, 0], d[:, 1]), self.h)
        s = d / self.h
        columns = [np.ones(len(d)), s[:, 0], s[:, 1]]
        if self.order == 2:
            columns += [s[:, 0] ** 2, s[:, 0] * s[:, 1], s[:, 1] ** 2]
        basis = np.column_stack(columns)
        moment = basis.T @ (w[:, None] * basis)
        if np.linalg.cond(moment) > 1e10:
            return np.empty(0, int), np.empty(0)
        # value at d = 0: first row of M^-1 applied to sum w_j basis_j f_j
        coefficients = np.linalg.solve(moment, np.eye(terms)[0])
        return index, w * (basis @ coefficients)

    def __call__(self, queries: FloatArray, values: FloatArray) -> FloatArray:
        values = np.asarray(values, dtype=float)
        queries = np.atleast_2d(np.asarray(queries, dtype=float))
        out = np.full((len(queries),) + values.shape[1:], np.nan)
        for k, q in enumerate(queries):
            index, w = self.weights(q)
            if index.size:
                out[k] = w @ values[index]
        return out


def surface_points(radius: float, theta_deg: Sequence[float] | FloatArray,
                   upper: bool = True) -> FloatArray:
    """Points at ``theta`` (degrees, from the front stagnation point) on the circle of
    ``radius`` about the origin, on the upper (y >= 0) or lower half."""
    t = np.radians(np.asarray(theta_deg, dtype=float))
    sign = 1.0 if upper else -1.0
    return np.column_stack([-radius * np.cos(t), sign * radius * np.sin(t)])


def tangent_directions(theta_deg: Sequence[float] | FloatArray, upper: bool = True) -> FloatArray:
    """Unit tangents along the surface in the direction of the attached flow (increasing
    theta, from the front toward the rear) on the upper or lower half."""
    t = np.radians(np.asarray(theta_deg, dtype=float))
    sign = 1.0 if upper else -1.0
    return np.column_stack([np.sin(t), sign * np.cos(t)])


def surface_traction(positions: FloatArray, forces: FloatArray, theta_deg: FloatArray,
                     width_deg: float, radius: float) -> tuple[FloatArray, FloatArray]:
    """The force per unit length of surface at ``theta`` (degrees from the front), both
    halves folded together, from the forces on the body's particles: (normal, tangential)
    components, normal outward, tangential along the attached flow (``tangent_directions``).

    Each particle's force, projected on its own normal and tangent, is spread over theta
    by a tent of half-width ``width_deg`` (the outer ring's angular spacing interpolates
    the particles linearly), folded at 0 and 180 degrees, so the integral of the normal
    part over the surface is the sum of the particles' normal projections. The pair
    forces point along the pairs, so this is the traction spread over about h / R in
    angle (boundary/wall_force.rs)."""
    x = np.asarray(positions, dtype=float)
    f = np.asarray(forces, dtype=float)
    r = np.hypot(x[:, 0], x[:, 1])
    normal = x / r[:, None]
    theta_w = np.degrees(np.arctan2(np.abs(x[:, 1]), -x[:, 0]))
    t = np.radians(theta_w)
    tangent = np.column_stack([np.sin(t), np.where(x[:, 1] >= 0.0, 1.0, -1.0) * np.cos(t)])
    f_n = np.einsum("ij,ij->i", f, normal)
    f_t = np.einsum("ij,ij->i", f, tangent)
    theta = np.asarray(theta_deg, dtype=float)[:, None]

    def tent(d: FloatArray) -> FloatArray:
        return np.maximum(0.0, 1.0 - np.abs(d) / width_deg) / np.radians(width_deg)

    direct = tent(theta - theta_w)
    images = tent(theta + theta_w) + tent(theta - (360.0 - theta_w))
    per_length = 1.0 / (2.0 * radius)  # two halves, R dtheta of arc each
    # Folded at the stagnation points the normal force is even in theta, the tangential odd
    # (the tangent turns over there).
    return (per_length * ((direct + images) @ f_n), per_length * ((direct - images) @ f_t))


def pressure_coefficient(p: FloatArray, p_inf: float, rho_inf: float, u_inf: float) -> FloatArray:
    return (np.asarray(p) - p_inf) / (0.5 * rho_inf * u_inf**2)


def recirculation_length(x: FloatArray, u: FloatArray, radius: float) -> float | None:
    """Distance (in the units of x) from the rear of the body (x = radius) to the point
    behind it where the centreline velocity ``u(x)`` turns from negative (the first
    reversed sample) back to positive, by linear interpolation between samples; 0 when no
    sample is reversed, None when the flow is still reversed at the last sample."""
    x, u = np.asarray(x, dtype=float), np.asarray(u, dtype=float)
    behind = (x >= radius) & np.isfinite(u)
    x, u = x[behind], u[behind]
    if x.size == 0:
        return None
    # The reversed flow starts at the first negative sample: the no-slip value at the
    # surface itself (zero but for noise) is not the end of a bubble.
    negative = np.flatnonzero(u < 0.0)
    if negative.size == 0:
        return 0.0
    positive = np.flatnonzero(u[negative[0]:] >= 0.0)
    if positive.size == 0:
        return None
    k = negative[0] + positive[0]
    x0 = x[k - 1] + (x[k] - x[k - 1]) * (-u[k - 1]) / (u[k] - u[k - 1])
    return float(x0 - radius)


def separation_angle(theta_deg: FloatArray, u_tangential: FloatArray) -> float | None:
    """The separation angle in degrees from the REAR stagnation point: the first theta (from
    the front) where ``u_tangential`` (the near-wall tangential velocity, or the wall shear)
    turns from the attached direction (positive) to reversed (negative), linearly
    interpolated; None when it never does."""
    theta, ut = np.asarray(theta_deg, dtype=float), np.asarray(u_tangential, dtype=float)
    ok = np.isfinite(ut)
    theta, ut = theta[ok], ut[ok]
    crossings = np.flatnonzero((ut[:-1] > 0.0) & (ut[1:] <= 0.0))
    if crossings.size == 0:
        return None
    k = crossings[0]
    t0 = theta[k] + (theta[k + 1] - theta[k]) * ut[k] / (ut[k] - ut[k + 1])
    return float(180.0 - t0)


def window_means(t: FloatArray, y: FloatArray, window: float) -> tuple[FloatArray, FloatArray]:
    """Means of ``y`` over consecutive windows of length ``window`` ending at the last time:
    (window end times, means), oldest first; windows with no sample are left out."""
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    if t.size == 0:
        return np.empty(0), np.empty(0)
    ends, means = [], []
    end = t[-1]
    while end - window >= t[0] - 1e-12 * max(1.0, abs(end)):
        inside = (t > end - window + 1e-12) & (t <= end + 1e-12)
        if inside.any():
            ends.append(end)
            means.append(float(y[inside].mean()))
        end -= window
    return np.array(ends[::-1]), np.array(means[::-1])


def steady_change(t: FloatArray, cd: FloatArray, span: float, window: float) -> float | None:
    """How much Cd changed over the last ``span``: (max - min) / |mean| of its means over
    windows of length ``window`` (which filter the acoustic fluctuation) covering the last
    ``span``; None when the record is shorter than ``span``."""
    t, cd = np.asarray(t, dtype=float), np.asarray(cd, dtype=float)
    if t.size == 0 or t[-1] - t[0] < span - 1e-9:
        return None
    recent = t >= t[-1] - span - 1e-9
    _, means = window_means(t[recent], cd[recent], window)
    if means.size < 2:
        return None
    return float((means.max() - means.min()) / abs(means.mean()))
