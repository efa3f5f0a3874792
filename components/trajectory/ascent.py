"""Atmospheric ascent: vertical rise, pitch-over and zero-angle-of-attack gravity turn.

Integrated with fixed-step RK4, a fixed number of steps per arc (so the end state is a
smooth function of the design: a step count that followed the duration would jump),
vectorised over several pitch-over angles at once so that a pitch-over search costs one
integration per batch.
Thrust is T_vac - p_a A_e, drag 1/2 rho V^2 Cd(M) S. The vertical rise does not integrate
gamma (V = 0 at lift-off makes gamma' singular): gamma stays 90 deg until the pitch-over
step. Staging between gravity-turn stages drops the inert mass (and the fairing with the
first stage) instantly.
"""

from dataclasses import dataclass

import numpy as np

from components.trajectory.air import air, air_table
from components.trajectory.compiled import integrate_ascent
from components.trajectory.dynamics import local_gravity, rk4, state_rates

# RK4 steps of the vertical rise and of each gravity-turn burn: about 1 s steps for a
# 16 s rise and a 160 s first-stage burn. On the examples (130-140 s burns) four times
# the steps move the end state by < 0.25 m and < 2 mm/s.
VERTICAL_STEPS, TURN_STEPS = 16, 160


@dataclass
class AscentHistory:
    """Time history of the ascent; arrays of shape (steps, n) for n pitch-over angles."""

    t: np.ndarray
    x: np.ndarray
    h: np.ndarray
    v: np.ndarray
    gamma: np.ndarray
    mass: np.ndarray
    thrust: np.ndarray
    drag: np.ndarray
    q: np.ndarray
    arc: list  # name of the arc of each step

    def end(self):
        """(t, x, h, V, gamma, mass) at the end of the ascent, before the next staging."""
        return (self.t[-1], self.x[-1], self.h[-1], self.v[-1], self.gamma[-1],
                self.mass[-1])

    def column(self, i):
        """The history of trajectory i alone (arrays of shape (steps, 1))."""
        return AscentHistory(**{name: getattr(self, name)[:, i:i + 1] for name in
                                ("t", "x", "h", "v", "gamma", "mass", "thrust", "drag", "q")},
                             arc=self.arc)

    def failure(self):
        """Per trajectory: a reason when the ascent failed, else ''.

        Falling back (all speed lost, or the ground hit) or descending (gamma < 0) before
        the end of the gravity turn: a zero-lift turn cannot climb again, and the free
        flight that follows neglects drag, so it must start on the way up.
        """
        fell = (self.v[1:] <= 1.0).any(axis=0) | (self.h[1:] < 0.0).any(axis=0)
        descends = (self.gamma < 0.0).any(axis=0)
        return np.where(fell, "falls back before the end of the gravity turn",
                        np.where(descends, "descends before the end of the gravity turn "
                                 "(pitch-over too large or thrust too low)", ""))


def _forces(vehicle, stage, h, speed, mass):
    """Thrust, drag and dynamic pressure (N, N, Pa) of the burning stage."""
    rho, pressure, sound = air(h)
    q = 0.5 * rho * speed**2
    thrust = stage.thrust_vac - pressure * stage.exit_area
    drag = q * vehicle.reference_area * vehicle.drag_coefficient(np.abs(speed) / sound)
    return thrust, drag, q


def _burn(vehicle, stage, m0, t0, y0, duration, vertical, compiled, steps):
    """Integrate one powered arc (vertical: y = (h, V); else y = (x, h, V, gamma)) in
    `steps` RK4 steps."""
    flow = stage.mass_flow
    n = y0.shape[1]
    tau = np.linspace(0.0, duration, steps + 1)[:, None] * np.ones(n)
    if compiled:
        ys = integrate_ascent(y0, np.full(n, duration), steps, m0, stage, vehicle, vertical,
                              air_table())
        return t0 + tau, m0 - flow * tau, ys

    def rates(tau, y):
        mass = m0 - flow * tau
        if vertical:
            thrust, drag, _ = _forces(vehicle, stage, y[0], y[1], mass)
            return np.stack((y[1], (thrust - drag) / mass - local_gravity(y[0])))
        thrust, drag, _ = _forces(vehicle, stage, y[1], y[2], mass)
        speed = np.maximum(y[2], 1.0)  # gamma' is singular at V = 0: the fall is caught after
        return np.stack(state_rates(y[1], speed, y[3], thrust / mass, drag / mass, 1.0, 0.0))

    ys = rk4(rates, y0, np.full(n, duration), steps, history=True)
    return t0 + tau, m0 - flow * tau, ys


def fly_ascent(vehicle, plan, pitch_over, compiled=True):
    """Fly the ascent for each pitch-over angle (rad, array of n); returns AscentHistory.

    compiled selects the numba integrator (else numpy; the same numbers, see tests).
    The vehicle must lift off (checked by the caller). The ascent ends at the burnout of
    stage `plan.gravity_turn_stages`, before its inert mass is dropped.
    """
    pitch = np.atleast_1d(np.asarray(pitch_over, dtype=float))
    n = pitch.size
    first = vehicle.stages[0]
    m0 = vehicle.ignition_mass(0)
    t, mass, ys = _burn(vehicle, first, m0, 0.0, np.zeros((2, n)), plan.vertical_time,
                        True, compiled, VERTICAL_STEPS)
    zeros = np.zeros_like(t)
    pieces = [(t, mass, zeros, ys[:, 0], ys[:, 1], np.full_like(t, np.pi / 2), first,
               "vertical rise")]
    state = np.stack((np.zeros(n), ys[-1, 0], ys[-1, 1], np.pi / 2 - pitch))
    start, mass0, remaining = t[-1, 0], mass[-1, 0], first.burn_time - plan.vertical_time
    for index in range(plan.gravity_turn_stages):
        stage = vehicle.stages[index]
        if index > 0:
            start, mass0, remaining = pieces[-1][0][-1, 0], vehicle.ignition_mass(index), \
                stage.burn_time
        t, mass, ys = _burn(vehicle, stage, mass0, start, state, remaining, False, compiled,
                            TURN_STEPS)
        pieces.append((t, mass, ys[:, 0], ys[:, 1], ys[:, 2], ys[:, 3], stage,
                       f"gravity turn, stage {index + 1}"))
        state = ys[-1]

    columns = {name: [] for name in ("t", "x", "h", "v", "gamma", "mass", "thrust", "drag",
                                     "q")}
    arcs = []
    for t, mass, x, h, v, gamma, stage, arc in pieces:
        thrust, drag, q = _forces(vehicle, stage, h, v, mass)
        for name, value in zip(columns, (t, x, h, v, gamma, mass, thrust, drag, q)):
            columns[name].append(value)
        arcs += [arc] * t.shape[0]
    return AscentHistory(**{k: np.concatenate(v) for k, v in columns.items()}, arc=arcs)


def lift_off_thrust_to_weight(vehicle):
    """Sea-level thrust over weight (local gravity) of the vehicle at lift-off."""
    first = vehicle.stages[0]
    _, pressure, _ = air(0.0)
    return (first.thrust_vac - pressure * first.exit_area) / (
        vehicle.ignition_mass(0) * local_gravity(0.0))
