"""Linear MPC baseline on (θ, ω) with a bounded motor torque, solved by OSQP every sample.

Model (eq. 1–2 without friction nonlinearity, discretized with step h):
    e_{k+1} = e_k + h ω_k + h²/(2J) u_k,   ω_{k+1} = (1 − h B/J) ω_k + h/J u_k,   e = θ − θ_ref.
Cost: Σ q_e e_k² + q_w ω_k² + r u_k² over the horizon, heavier terminal weights on e_N and ω_N.
Constraints: |u_k| <= u_max, |ω_k| <= ω_max. The first input is applied as a TorqueReference (plus
the believed Coulomb friction as feed-forward); the QP is warm-started from the previous solution.
Far from the target the drive cruises; the MPC engages once the target is within twice the
stopping distance at u_max; once at rest on the target it commands zero torque for one sample
and then the brake (which holds after its dead time, the drive keeping that zero torque).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from predstop import _core
from predstop.errors import require


# OSQP outcomes whose first input is used: converged, converged to the loose tolerance, or the
# iteration cap reached from a warm start (still a feasible-side iterate, clipped to the bounds).
_USABLE_STATUSES = ("solved", "solved inaccurate", "maximum iterations reached")


@dataclass(frozen=True)
class MpcParams:
    target_rad: float
    inertia_kgm2: float
    viscous_nms_per_rad: float
    coulomb_torque_nm: float
    torque_limit_nm: float
    speed_limit_rad_s: float
    step_s: float = 2e-3  # h: MPC model step [s]
    horizon: int = 50  # N steps (100 ms at h = 2 ms)
    # Weights tuned on `paper` over a grid (q_w ∈ {0, 3, 30}, r ∈ {1e3, 1e4}, terminal ∈ {10, 100},
    # q_e ∈ {1e4, 1e5}): this set gives the smallest overshoot.
    weight_angle: float = 1e4  # q_e [1/rad²]
    weight_speed: float = 30.0  # q_w [s²/rad²]
    weight_torque: float = 1e4  # r [1/(N·m)²]
    terminal_factor: float = 10.0  # terminal weights = factor × stage weights
    hold_band_rad: float = math.radians(0.2)  # at rest within this band: brake and hold
    rest_speed_rad_s: float = math.radians(2.0)

    def __post_init__(self) -> None:
        for name in ("inertia_kgm2", "torque_limit_nm", "speed_limit_rad_s", "step_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise _core.ParameterError(f"MpcParams.{name}: must be finite and > 0 (got {value!r})")
        if self.horizon < 2:
            raise _core.ParameterError(f"MpcParams.horizon: must be >= 2 (got {self.horizon})")


@dataclass
class MpcController:
    """Callable controller for the engine: Estimate → Command, OSQP solve per sample."""

    params: MpcParams
    solve_times_s: list[float] = field(default_factory=list)
    failures: int = 0

    def __post_init__(self) -> None:
        osqp = require("osqp", "mpc", "the MPC baseline (controller mpc)")
        sparse = require("scipy.sparse", "mpc", "the MPC baseline (controller mpc)")
        p = self.params
        n, h, J = p.horizon, p.step_s, p.inertia_kgm2
        b = p.viscous_nms_per_rad / J
        self._A = np.array([[1.0, h], [0.0, 1.0 - h * b]])
        self._B = np.array([h * h / (2 * J), h / J])
        nx = 2 * n  # x_1..x_N
        nv = nx + n  # + u_0..u_{N-1}
        q = np.tile([p.weight_angle, p.weight_speed], n)
        q[-2:] *= p.terminal_factor
        P = sparse.diags(np.concatenate([q, np.full(n, p.weight_torque)]), format="csc")
        # Dynamics: x_{k+1} − A x_k − B u_k = 0 (x_0 enters the right-hand side).
        rows, cols, vals = [], [], []
        for k in range(n):
            for i in range(2):
                rows.append(2 * k + i); cols.append(2 * k + i); vals.append(1.0)
                rows.append(2 * k + i); cols.append(nx + k); vals.append(-self._B[i])
                if k > 0:
                    for j in range(2):
                        if self._A[i, j] != 0.0:
                            rows.append(2 * k + i); cols.append(2 * (k - 1) + j); vals.append(-self._A[i, j])
        dyn = sparse.csc_matrix((vals, (rows, cols)), shape=(nx, nv))
        bounds = sparse.eye(nv, format="csc")
        self._Aqp = sparse.vstack([dyn, bounds], format="csc")
        inf = np.inf
        box_lo = np.concatenate([np.tile([-inf, -p.speed_limit_rad_s], n), np.full(n, -p.torque_limit_nm)])
        self._box_lo = box_lo
        self._eq = np.zeros(nx)
        self._solver = osqp.OSQP()
        self._solver.setup(P, np.zeros(nv), self._Aqp, np.concatenate([self._eq, box_lo]),
                           np.concatenate([self._eq, -box_lo]), verbose=False, warm_starting=True,
                           polishing=False, eps_abs=1e-6, eps_rel=1e-6, max_iter=4000)
        self._nx = nx
        self._engaged = False
        self._zero_torque_sent = False
        self._holding = False

    def _solve(self, error: float, speed: float) -> float | None:
        x0 = np.array([error, speed])
        self._eq[:2] = self._A @ x0
        # The speed bound never excludes the current state (it would make the QP infeasible).
        limit = max(self.params.speed_limit_rad_s, 1.01 * abs(speed))
        self._box_lo[1:self._nx:2] = -limit
        lo = np.concatenate([self._eq, self._box_lo])
        hi = np.concatenate([self._eq, -self._box_lo])
        start = time.perf_counter()
        self._solver.update(l=lo, u=hi)
        res = self._solver.solve(raise_error=False)
        self.solve_times_s.append(time.perf_counter() - start)
        usable = res.info.status in _USABLE_STATUSES and res.x is not None and np.isfinite(res.x[self._nx])
        if not usable:
            self.failures += 1
            return None
        return float(np.clip(res.x[self._nx], -self.params.torque_limit_nm, self.params.torque_limit_nm))

    def __call__(self, est: "_core.Estimate") -> "_core.Command":
        p = self.params
        if not all(math.isfinite(v) for v in (est.time, est.angle, est.speed)):
            return _core.Command(kind=_core.CommandKind.BRAKE, fire_time=0.0)
        if self._holding:
            return _core.Command(kind=_core.CommandKind.HOLD, fire_time=est.time)
        error = est.angle - p.target_rad
        a_max = p.torque_limit_nm / p.inertia_kgm2
        reach = est.speed * est.speed / (2 * a_max)
        if not self._engaged:
            if abs(error) > 2 * reach + abs(est.speed) * p.step_s * 4:
                return _core.Command(kind=_core.CommandKind.DRIVE)
            self._engaged = True
        if self._zero_torque_sent:
            # The brake engages after its dead time; meanwhile the drive holds the zero torque.
            self._holding = True
            return _core.Command(kind=_core.CommandKind.HOLD, fire_time=est.time)
        if abs(error) <= p.hold_band_rad and abs(est.speed) <= p.rest_speed_rad_s:
            self._zero_torque_sent = True
            return _core.Command(kind=_core.CommandKind.TORQUE_REFERENCE, torque_reference=0.0)
        u = self._solve(error, est.speed)
        if u is None:  # no solution this sample: the safe stop
            return _core.Command(kind=_core.CommandKind.BRAKE, fire_time=est.time)
        # Coulomb feed-forward along the motion, or towards the target when nearly at rest (so
        # that small corrections overcome stiction instead of stalling in front of the target).
        moving = abs(est.speed) > p.rest_speed_rad_s
        friction = p.coulomb_torque_nm * math.copysign(1.0, est.speed if moving else -error)
        return _core.Command(kind=_core.CommandKind.TORQUE_REFERENCE, torque_reference=u + friction)
