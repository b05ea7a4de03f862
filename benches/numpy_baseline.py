"""A straightforward vectorised NumPy implementation of the paper mode (eq. 3-21 with the
readings of docs/ALGORITHM.md, "Readings of the paper"), for comparison with the Rust controller.

Every membership function is an array over the direction grid, built from (points x circles x
bins) arrays: O(M N) memory and work, no loop over bins. The segmentation of eq. 10, 11 loops
over edges (a handful per scan). It follows the same readings of the paper as the Rust code
(window test of eq. 3 as the exact swept-footprint test, the interval minimum of eq. 4, eq. 14
centred at wrap_half(phi_Mk - phi_star), the free distance of eq. 15 with h = w_min / 2 + d_s,
argmax with ties), so both give the same heading, speed and turn to within one bin.

    from numpy_baseline import Baseline
    b = Baseline(circles=[(0, 0, 0.35), (0.18, 0.43, 0.25), (0.18, -0.43, 0.25)])
    cmd = b.step(points, goal)          # dict: heading, speed, turn, omega, gate_open, gaps
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

TIE_EPS = 1e-12


def wrap(a):
    """Map into [-pi, pi) (as the Rust `wrap`)."""
    r = np.mod(np.asarray(a, dtype=float) + math.pi, 2 * math.pi) - math.pi
    return np.where(r >= math.pi, r - 2 * math.pi, r)


def wrap_half(a):
    """Map into [-pi/2, pi/2)."""
    r = np.mod(np.asarray(a, dtype=float) + math.pi / 2, math.pi) - math.pi / 2
    return np.where(r >= math.pi / 2, r - math.pi, r)


def argmax_with_ties(values: np.ndarray, phi: np.ndarray, preferred: float) -> int:
    """Among bins within 1e-12 of the maximum, the one nearest `preferred`, then the lowest k."""
    top = values.max()
    dist = np.where(values >= top - TIE_EPS, np.abs(wrap(phi - preferred)), np.inf)
    return int(np.argmin(dist))


@dataclass
class Baseline:
    """Paper-mode controller. `circles`: (x, y, r) rows, robot frame; parameters as `Params`."""

    circles: list
    safe_distance: float = 0.2
    t_threshold: float = 2.0
    r_threshold: float = 2.0
    t_eta: float = 0.2
    r_eta: float = 0.2
    v_max: float = 0.5
    omega_max: float = math.radians(60.0)
    rotation: bool = True
    directions: int = 720
    tables: dict = field(init=False)

    def __post_init__(self) -> None:
        self.c = np.asarray(self.circles, dtype=float).reshape(-1, 3)
        n = self.directions
        self.phi = -math.pi + 2 * math.pi * np.arange(n) / n
        self.cos, self.sin = np.cos(self.phi), np.sin(self.phi)
        cx, cy, r = self.c[:, 0:1], self.c[:, 1:2], self.c[:, 2:3]
        along = cx * self.cos + cy * self.sin  # (K, N)
        cross = cx * self.sin - cy * self.cos
        disc = r**2 - cross**2
        contour = np.where(disc >= 0, along + np.sqrt(np.maximum(disc, 0)), 0.0).max(axis=0)
        proj = -self.sin * cx + self.cos * cy  # normal projection (eq. 2)
        width = (proj + r).max(axis=0) - (proj - r).min(axis=0)
        k_star = argmax_with_ties(-width, self.phi, 0.0)
        self.tables = {
            "contour": np.maximum(contour, 0.0),
            "width": width,
            "w_min": width.min(),
            "w_max": width.max(),
            "k_star": k_star,
            "phi_star": self.phi[k_star],
        }

    # -- eq. 3 windows, vectorised over (points, circles, bins)
    def _windows(self, p: np.ndarray, centers: np.ndarray, big_r: np.ndarray) -> np.ndarray:
        """(M, N) bool: bin k in the union over circles of the window of point j."""
        q = p[:, None, :] - centers[None, :, :]  # (M, K, 2)
        rho = np.hypot(q[..., 0], q[..., 1])
        beta = np.arctan2(q[..., 1], q[..., 0])
        with np.errstate(divide="ignore", invalid="ignore"):
            half = np.where(rho > big_r, np.arcsin(np.minimum(big_r / rho, 1.0)), math.pi / 2)
        inside = np.abs(wrap(self.phi[None, None, :] - beta[..., None])) < half[..., None]
        return inside.any(axis=1)

    def step(self, points, goal, full_circle: bool = True) -> dict:
        """One cycle on an (M, 2) point array (robot frame) and a goal (robot frame)."""
        t = self.tables
        ds = self.safe_distance
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        # angular order, ties by range
        ang = np.arctan2(pts[:, 1], pts[:, 0])
        rng = np.hypot(pts[:, 0], pts[:, 1])
        order = np.lexsort((np.arange(len(pts)), rng, ang))
        pts, rng = pts[order], rng[order]
        gx, gy = float(goal[0]), float(goal[1])
        goal_dist = math.hypot(gx, gy)
        phi_g = math.atan2(gy, gx) if goal_dist > 0 else 0.0
        centers = self.c[:, :2]
        big_r = self.c[:, 2] + ds

        # eq. 3, 4: t_mu_O from the nearest point whose window holds the bin
        near = rng < self.t_threshold
        pn, dn = pts[near], rng[near]
        if len(pn):
            win = self._windows(pn, centers, big_r)
            nearest = np.where(win, dn[:, None], np.inf).min(axis=0)
        else:
            nearest = np.full(self.directions, np.inf)
        lr = t["contour"]
        grade = np.clip((nearest - lr - ds) / (self.t_threshold - lr - ds), 0.0, 1.0)
        t_mu_o = np.where(np.isfinite(nearest), grade, 1.0)
        # eq. 5, 6
        gmax = min(1.0, goal_dist / self.t_threshold)
        t_mu_g = gmax - (gmax - self.t_eta * gmax) * np.abs(wrap(self.phi - phi_g)) / math.pi
        # eq. 7-9
        t_mix = t_mu_g * t_mu_o
        k_out = argmax_with_ties(t_mix, self.phi, phi_g)
        heading, speed = float(self.phi[k_out]), float(t_mix[k_out] * self.v_max)

        # the gate: footprint turned towards the goal, travel direction phi_G
        cg, sg = math.cos(phi_g), math.sin(phi_g)
        rot = np.stack(
            [cg * centers[:, 0] - sg * centers[:, 1], sg * centers[:, 0] + cg * centers[:, 1]],
            axis=1,
        )
        gate_open = True
        if len(pn):
            q = pn[:, None, :] - rot[None, :, :]
            rho = np.hypot(q[..., 0], q[..., 1])
            beta = np.arctan2(q[..., 1], q[..., 0])
            with np.errstate(divide="ignore", invalid="ignore"):
                half = np.where(rho > big_r, np.arcsin(np.minimum(big_r / rho, 1.0)), math.pi / 2)
            gate_open = not bool((np.abs(wrap(phi_g - beta)) < half).any())

        turn, gaps = 0.0, 0
        if self.rotation:
            if gate_open:
                r_mu_o = np.zeros(self.directions)
                rgmax = 1.0
            else:
                r_mu_o, rgmax, gaps = self._rotational_obstacle(pts, rng, full_circle, (gx, gy))
            r_mu_g = rgmax - (rgmax - self.r_eta * rgmax) * np.abs(wrap(self.phi - phi_g)) / math.pi
            r_mix = np.maximum(r_mu_g, r_mu_o)
            turn = float(self.phi[argmax_with_ties(r_mix, self.phi, 0.0)])
        omega = turn / math.pi * self.omega_max
        if goal_dist == 0.0:
            speed, turn, omega = 0.0, 0.0, 0.0
        return {
            "heading": heading,
            "speed": speed,
            "turn": turn,
            "omega": omega,
            "gate_open": gate_open,
            "gaps": gaps if not gate_open else 0,
        }

    def _rotational_obstacle(self, pts, rng, full_circle, goal):
        """eq. 10-17: (r_mu_O, height of r_mu_G, number of movable gaps)."""
        t = self.tables
        ds = self.safe_distance
        n = self.directions
        ring = pts[rng < self.r_threshold]
        m = len(ring)
        gaps = []
        if m >= 2:
            nxt = np.roll(ring, -1, axis=0)
            step = np.hypot(*(ring - nxt).T)
            last = m if full_circle else m - 1
            edges = np.nonzero(step[:last] > 2 * ds)[0]
            ne = len(edges)
            if full_circle and ne == 1:
                j = edges[0]
                gaps.append((ring[j], ring[(j + 1) % m]))
            else:
                for e, j in enumerate(edges):
                    if e > 0:
                        a_idx = np.arange(edges[e - 1] + 1, j + 1)
                    elif full_circle:
                        a_idx = (
                            np.arange(edges[-1] + 1, edges[-1] + 1 + (j + m - edges[-1]) % m) % m
                        )
                    else:
                        a_idx = np.arange(0, j + 1)
                    b_start = (j + 1) % m
                    if e + 1 < ne:
                        b_len = edges[e + 1] - j
                    elif full_circle:
                        b_len = (edges[0] + m - j) % m
                    else:
                        b_len = m - 1 - j
                    b_idx = (b_start + np.arange(b_len)) % m
                    a, b = ring[j], ring[b_start]
                    da = np.hypot(*(ring[b_idx] - a).T)
                    db = np.hypot(*(ring[a_idx] - b).T)
                    if da.min() <= db.min():
                        gaps.append((a, ring[b_idx[np.argmin(da)]]))
                    else:
                        gaps.append((ring[a_idx[np.argmin(db)]], b))
        # eq. 11-14: movable gaps and their triangles
        w_min, w_max = t["w_min"], t["w_max"]
        gx, gy = goal
        gd = math.hypot(gx, gy)
        mus, centres = [], []
        for a, b in gaps:
            w = math.hypot(a[0] - b[0], a[1] - b[1])
            if not w > w_min + 2 * ds:
                continue
            c = ((a[0] + b[0]) * 0.5, (a[1] + b[1]) * 0.5)
            mc = math.hypot(*c)
            gm = math.hypot(gx - c[0], gy - c[1])
            detour = gd / (mc + gm) if mc + gm > 0 else 1.0
            mus.append((w_max + 2 * ds) / w * detour)
            centres.append(float(wrap_half(math.atan2(c[1], c[0]) - t["phi_star"])))
        mu = np.asarray(mus)
        norm = max(1.0, mu.max()) if len(mu) else 1.0
        if len(mu):
            tri = (mu / norm)[:, None] * np.maximum(
                0.0,
                1.0
                - np.abs(wrap_half(self.phi[None, :] - np.asarray(centres)[:, None]))
                / (math.pi / 2),
            )
            r_mu_m = tri.max(axis=0)
        else:
            r_mu_m = np.zeros(n)
        # eq. 15: free distance in a band of half-width h, the environment width and its MF
        h = w_min / 2 + ds
        near_r = rng < self.r_threshold
        pr, dr = pts[near_r], rng[near_r]
        if len(pr):
            with np.errstate(divide="ignore", invalid="ignore"):
                half = np.where(dr > 0, np.arcsin(np.minimum(1.0, h / dr)), math.pi / 2)
            beta = np.arctan2(pr[:, 1], pr[:, 0])
            inside = np.abs(wrap(self.phi[None, :] - beta[:, None])) < half[:, None]
            free = np.where(inside, dr[:, None], self.r_threshold).min(axis=0)
        else:
            free = np.full(n, self.r_threshold)
        q = n // 4
        w_e = np.roll(free, -q) + np.roll(free, q)
        shifted = np.roll(w_e, -(t["k_star"] - n // 2))
        with np.errstate(divide="ignore"):
            r_mu_e = np.where(shifted > 0, np.minimum(1.0, (w_min + 2 * ds) / shifted), 1.0)
        # eq. 16, 17
        fix = (np.abs(self.phi) <= math.pi / 2).astype(float)
        r_mu_o = np.minimum(np.maximum(r_mu_m, r_mu_e), fix)
        height = min(
            1.0, (1.0 / mu[mu > 0]).min() if (mu > 0).any() else 1.0, w_e.min() / (w_max + 2 * ds)
        )
        return r_mu_o, height, len(mu)
