"""Optimal ascent of a fixed vehicle: ascent, free-flight TPBVP, pitch-over choice, result.

`TrajectorySolver.solve(vehicle)` flies the vertical rise, pitch-over and gravity turn,
then solves the free flight: a Newton-type shooting solve warm-started from the previous
solution when there is one; when that fails, continuation from the last solved vehicle
(the vehicle and flight plan blended from that one to this one in steps, each solve
starting from the last); only without a solved vehicle, or when the continuation
fails, a particle swarm search seeds the Newton solve (tried with SWARM_ATTEMPTS
seeds from `seed` on).

The last burn is not limited to the last stage's load: a vehicle short of propellant
burns on (in the model) until it reaches the orbit, so its propellant margin is
negative and varies smoothly with the design. Whether a vehicle reaches orbit is that
margin's sign, not the swarm's luck. A vehicle that cannot reach the orbit gives a
result with `reaches_orbit = False` and a `reason`, never an exception. With no pitch-over in the flight plan the solver picks the
one that minimises the last burn: a grid of pitch-over angles flown as one vectorised
batch, then a bounded Brent search (scipy) around the best of them.
"""

import time
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import minimize_scalar

from components.trajectory.air import air
from components.trajectory.ascent import fly_ascent, lift_off_thrust_to_weight
from components.trajectory.dynamics import GAMMA, LG, LV, H, V, X, optimal_steering
from components.trajectory.free_flight import FreeFlight
from components.trajectory.vehicle import blend, blendable

PITCH_OVER_RANGE = np.radians((0.1, 15.0))  # searched when the flight plan leaves it free
PITCH_OVER_GRID = 9
PITCH_OVER_TOLERANCE = np.radians(1e-3)
SWARM_ATTEMPTS = 4  # seeds tried, from the solver's own, before a cold solve gives up
# continuation from the last solved vehicle: first step, smallest step (fractions of the
# way), and the most steps tried
CONTINUATION_FIRST_STEP, CONTINUATION_SMALLEST_STEP, CONTINUATION_STEPS = 0.5, 1.0 / 512, 60


@dataclass
class TrajectoryResult:
    """What a solve found. Masses kg, times s, lengths m, speeds m/s, angles rad."""

    reaches_orbit: bool
    converged: bool
    reason: str
    pitch_over: float  # rad
    target: tuple  # (h, V, gamma) in the frame flown
    gravity_turn_end: dict = field(default_factory=dict)  # t, x, h, v, gamma, mass
    coast_duration: float = 0.0
    last_burn_duration: float = 0.0
    last_stage_propellant_used: float = 0.0
    propellant_margin: float = 0.0
    final: dict = field(default_factory=dict)  # t, x, h, v, gamma, mass
    insertion_error: tuple = (0.0, 0.0, 0.0)  # h, V, gamma
    max_dynamic_pressure: float = 0.0
    max_axial_acceleration: float = 0.0  # m/s^2
    costates_initial: tuple = ()
    unknowns: tuple = ()  # the solved unknowns z of the free flight (see FreeFlight)
    coast_problem: bool = False  # z is that of the problem with coast
    integrations: int = 0  # trajectories integrated in free flight (swarm included)
    wall_time: float = 0.0
    history: dict = field(default_factory=dict)  # t, x, h, v, gamma, mass, alpha, q, ...


def _point(t, x, h, v, gamma, mass):
    return {"t": float(t), "x": float(x), "h": float(h), "v": float(v),
            "gamma": float(gamma), "mass": float(mass)}


class TrajectorySolver:
    """Solves the optimal ascent of vehicles for one mission and flight plan.

    Keeps the last solution to warm-start the next solve (nearby vehicles converge in a
    few Newton steps); the particle swarm is seeded with `seed`, so equal inputs give
    equal results.
    """

    def __init__(self, mission, plan, seed=0, compiled=True):
        self.mission, self.plan, self.seed, self.compiled = mission, plan, seed, compiled
        self._warm = {}  # unknown vector of the last full solve, per problem size
        self._jacobians = {}  # and the Jacobian of the conditions there
        self._anchor = None  # (vehicle, vertical time, pitch, problem size, z) last solved
        self.swarm_searches = 0  # solves that fell back to the particle swarm
        self.continuations = 0  # solves reached by continuation from the last vehicle

    def solve(self, vehicle):
        """Optimal ascent of `vehicle`; a TrajectoryResult."""
        started = time.perf_counter()
        result = self._solve(vehicle)
        result.wall_time = time.perf_counter() - started
        return result

    def _solve(self, vehicle):
        plan = self.plan
        pitch = plan.pitch_over if plan.pitch_over is not None else float("nan")
        target = self.mission.target()
        if plan.gravity_turn_stages >= len(vehicle.stages):
            raise ValueError(f"gravity turn stages = {plan.gravity_turn_stages} must be fewer "
                             f"than the {len(vehicle.stages)} stages")
        reason = ""
        weight_ratio = lift_off_thrust_to_weight(vehicle)
        if weight_ratio <= 1.0:
            reason = f"cannot lift off: thrust-to-weight at lift-off = {weight_ratio:.3f} <= 1"
        elif plan.vertical_time >= vehicle.stages[0].burn_time:
            reason = (f"vertical time = {plan.vertical_time:g} s is not shorter than the first "
                      f"stage burn of {vehicle.stages[0].burn_time:.1f} s")
        if reason:
            return TrajectoryResult(False, False, reason, pitch, target)
        if plan.pitch_over is None:
            pitch = self._best_pitch_over(vehicle)
        return self._fly(vehicle, pitch, history=True)

    def _fly(self, vehicle, pitch, history=False, ascent=None):
        """Solve the whole ascent for one pitch-over angle (rad)."""
        plan, target = self.plan, self.mission.target()
        ascent = ascent or fly_ascent(vehicle, plan, [pitch])
        reason = ascent.failure()[0]
        if reason:
            return TrajectoryResult(False, False, str(reason), pitch, target)
        t, x, h, v, gamma, mass = (float(value[0]) for value in ascent.end())
        turn_end = _point(t, x, h, v, gamma, mass)
        problem, z, converged = self._free_flight(vehicle, (x, h, v, gamma), pitch)
        result = self._result(vehicle, problem, z, converged, pitch, turn_end)
        if history:
            result.history = self._history(ascent, problem, z)
            result.max_dynamic_pressure = float(result.history["q"].max())
            result.max_axial_acceleration = float(result.history["axial_acceleration"].max())
        return result

    def _free_flight(self, vehicle, start, pitch=None):
        """(problem, z, converged) of the free flight from start = (x, h, V, gamma).

        Warm start first; else continuation from the last solved vehicle (when pitch,
        the pitch-over flown in rad, is given); else the swarm and Newton on the problem
        without coast, then, when the plan has a coast, continuation in the coast
        duration. A coast problem with no positive solution falls back to the solution
        without coast.
        """
        target, stage = self.mission.target(), self.plan.gravity_turn_stages
        direct = FreeFlight(vehicle, start, stage, False, target, self.compiled)
        coasting = FreeFlight(vehicle, start, stage, True, target, self.compiled)
        problem = coasting if self.plan.coast else direct
        warm = self._warm.get(problem.size)
        if warm is not None:
            if problem.size in self._jacobians:
                z, _, converged = problem.chord(warm, self._jacobians[problem.size])
                if converged:
                    return problem, z, True  # warm stays: the next perturbation starts there
            z, _, converged = problem.refine(warm)
            if converged:
                self._remember(problem, z, vehicle, pitch)
                return problem, z, True
        if pitch is not None and self._anchor is not None:
            z = self._continue(vehicle, pitch, problem)
            if z is not None:
                self.continuations += 1
                self._remember(problem, z, vehicle, pitch)
                return problem, z, True
        self.swarm_searches += 1
        for attempt in range(SWARM_ATTEMPTS):
            z, _, converged = direct.refine(direct.search(self.seed + attempt))
            if converged:
                self._remember(direct, z, vehicle, pitch)
                break
        if self.plan.coast and converged:
            with_coast, coast_converged = coasting.coast_from(z)
            if coast_converged:
                self._remember(coasting, with_coast, vehicle, pitch)
                coasting.integrations += direct.integrations
                return coasting, with_coast, True
        return direct, z, converged

    def _continue(self, vehicle, pitch, problem):
        """z of `problem` (the free flight of `vehicle`) reached by continuation from the
        last solved vehicle, or None.

        The vehicle, vertical time and pitch-over are blended from the last solved ones
        to these, s from 0 to 1; each step's solve starts from the secant prediction of
        the last two. The step doubles after a success and halves after a failure.
        """
        old, old_vertical, old_pitch, size, z = self._anchor
        if size != problem.size or not blendable(old, vehicle):
            return None
        done, step, path = 0.0, CONTINUATION_FIRST_STEP, [(0.0, z)]
        for _ in range(CONTINUATION_STEPS):
            s = min(done + step, 1.0)
            plan = replace(self.plan, vertical_time=(1 - s) * old_vertical
                           + s * self.plan.vertical_time)
            middle = blend(old, vehicle, s)
            ascent = fly_ascent(middle, plan, [(1 - s) * old_pitch + s * pitch])
            trial = None
            if not ascent.failure()[0]:
                start = tuple(float(value[0]) for value in ascent.end()[1:5])
                flight = FreeFlight(middle, start, plan.gravity_turn_stages, problem.coast,
                                    problem.target, self.compiled)
                guess = path[-1][1]
                if len(path) > 1:  # secant predictor along the path
                    (s0, z0), (s1, z1) = path[-2], path[-1]
                    guess = z1 + (z1 - z0) * (s - s1) / (s1 - s0)
                trial, _, converged = flight.refine(guess)
                trial = trial if converged else None
            if trial is None:
                step /= 2.0
                if step < CONTINUATION_SMALLEST_STEP:
                    return None
                continue
            if s == 1.0:
                return trial
            done, step = s, min(2.0 * step, 1.0)
            path.append((s, trial))
        return None

    def _remember(self, problem, z, vehicle, pitch):
        """Keep a full solve's unknowns and Jacobian to start the next solves from, and
        its vehicle to continue from."""
        self._warm[problem.size] = z
        if pitch is not None:
            self._anchor = (vehicle, self.plan.vertical_time, pitch, problem.size, z)
        jacobian = problem.jacobian(z)
        if np.all(np.isfinite(jacobian)):
            self._jacobians[problem.size] = jacobian
        else:
            self._jacobians.pop(problem.size, None)

    def _best_pitch_over(self, vehicle):
        """Pitch-over angle (rad) that minimises the last burn."""
        grid = np.linspace(*PITCH_OVER_RANGE, PITCH_OVER_GRID)
        batch = fly_ascent(vehicle, self.plan, grid)
        costs = np.full(grid.size, np.inf)
        for i, angle in enumerate(grid):
            ascent = batch.column(i)
            result = self._fly(vehicle, angle, ascent=ascent)
            if result.converged:
                costs[i] = result.last_burn_duration
        if not np.isfinite(costs).any():
            return float(grid[0])
        best = int(np.argmin(costs))
        low, high = grid[max(best - 1, 0)], grid[min(best + 1, grid.size - 1)]

        def last_burn(angle):
            result = self._fly(vehicle, angle)
            return result.last_burn_duration if result.converged else 1e9

        found = minimize_scalar(last_burn, bounds=(low, high), method="bounded",
                                options={"xatol": PITCH_OVER_TOLERANCE})
        return float(found.x) if found.fun <= costs[best] else float(grid[best])

    def _result(self, vehicle, problem, z, converged, pitch, turn_end):
        run = problem.propagate(z[:, None])
        coast, burn = (float(d[0]) for d in problem.durations(z[:, None]))
        last = vehicle.stages[-1]
        used = last.mass_flow * burn
        margin = last.propellant_mass - used
        final_mass = vehicle.ignition_mass(len(vehicle.stages) - 1) - used
        fixed = sum(arc.duration for arc in problem.arcs if arc.duration is not None)
        y = run.final[:, 0]
        target = problem.target
        reason = ""
        if not converged:
            reason = "no trajectory reaches the orbit (the shooting solve did not converge)"
        elif margin < 0.0:
            reason = (f"not enough propellant: the last burn needs {used:.1f} kg, "
                      f"{last.propellant_mass:.1f} kg are loaded")
        return TrajectoryResult(
            reaches_orbit=not reason, converged=converged, reason=reason,
            pitch_over=float(pitch), target=tuple(float(v) for v in target),
            gravity_turn_end=turn_end, coast_duration=coast, last_burn_duration=burn,
            last_stage_propellant_used=used, propellant_margin=margin,
            final=_point(turn_end["t"] + fixed + coast + burn, y[X], y[H], y[V], y[GAMMA],
                         final_mass),
            insertion_error=tuple(float(v) for v in y[[H, V, GAMMA]] - target),
            costates_initial=tuple(float(v) for v in z[:3]),
            unknowns=tuple(float(v) for v in z), coast_problem=problem.coast,
            integrations=problem.integrations)

    def _history(self, ascent, problem, z):
        """Time history of the solved ascent and free flight, with derived quantities."""
        columns = {"t": [ascent.t[:, 0]], "x": [ascent.x[:, 0]], "h": [ascent.h[:, 0]],
                   "v": [ascent.v[:, 0]], "gamma": [ascent.gamma[:, 0]],
                   "mass": [ascent.mass[:, 0]], "alpha": [np.zeros(ascent.t.shape[0])],
                   "thrust": [ascent.thrust[:, 0]], "drag": [ascent.drag[:, 0]]}
        arcs = list(ascent.arc)
        start = ascent.t[-1, 0]
        for arc, tau, ys in problem.propagate(z[:, None], history=True).history:
            y = ys[:, :, 0]
            tau = tau[:, 0]
            cos_a, sin_a = optimal_steering(y[:, V], y[:, LV], y[:, LG])
            values = {"t": start + tau, "x": y[:, X], "h": y[:, H], "v": y[:, V],
                      "gamma": y[:, GAMMA], "mass": arc.mass - arc.mass_flow * tau,
                      "alpha": np.arctan2(sin_a, cos_a) if arc.thrust > 0 else 0.0 * tau,
                      "thrust": np.full(tau.size, arc.thrust), "drag": np.zeros(tau.size)}
            for name, value in values.items():
                columns[name].append(value)
            arcs += [arc.name] * tau.size
            start += tau[-1]
        history = {name: np.concatenate(parts) for name, parts in columns.items()}
        rho, _, _ = air(history["h"])
        history["q"] = 0.5 * rho * history["v"] ** 2
        history["axial_acceleration"] = (history["thrust"] - history["drag"]) / history["mass"]
        history["arc"] = np.array(arcs)
        return history

