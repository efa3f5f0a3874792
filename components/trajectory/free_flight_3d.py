"""The three-dimensional free flight (DESIGN.md, section 5) as a shooting problem.

Unknowns: the initial costates (l_r, l_v), the coast duration (with a coast) and the last
burn. Terminal conditions at the end of the last burn: |r| = Re + h_p, r . v = 0,
|v| = V_p (vis-viva at perigee) and the inclination, (r x v) . z = |r x v| cos i; the
node and the position in the orbit are free, so the costates are orthogonal to the two
rotations that keep the final state on the target (about z and about the orbit normal).
On the equator (i = 0 or 180 deg) the inclination condition is singular: there r_z = 0
and v_z = 0, with the rotation about z left free.

A cold solve starts from the planar problem in the plane of the start state, whose
solution maps exactly onto an in-plane three-dimensional one (costates through the
Jacobian of (h, V, gamma) in (r, v)); the target inclination is then reached by
continuation from the inclination of that plane.
"""

import numpy as np

from components.trajectory.compiled import FREE_FLIGHT_3D, integrate_free_flight
from components.trajectory.dynamics import EARTH_RADIUS
from components.trajectory.dynamics_3d import L_R, L_V, Q_3D, SIZE_3D, VEL, R, hamiltonian_3d
from components.trajectory.free_flight import FreeFlight
from components.trajectory.shooting import MASS_FLOOR, ShootingProblem

EQUATORIAL = 1e-9  # rad: an inclination this close to 0 or 180 deg is the equator
# Scales of the terminal conditions: m, sin(gamma), m/s, cos(i), rotation (1), rotation.
RESIDUAL_SCALE = np.array([1.0e3, 1.0e-2, 10.0, 1.0e-2, 1.0, 1.0])
# On the equator: m, sin(gamma), m/s, r_z m, rotation about z (1), v_z m/s.
EQUATORIAL_SCALE = np.array([1.0e3, 1.0e-2, 10.0, 1.0e3, 1.0, 10.0])
# Converged when every condition (unscaled) is below; then H_f + 1 and the coast's.
TOLERANCE = np.array([1.0e-3, 1.0e-9, 1.0e-5, 1.0e-10, 1.0e-9, 1.0e-9, 1.0e-8, 1.0e-8])
EQUATORIAL_TOLERANCE = np.array([1.0e-3, 1.0e-9, 1.0e-5, 1.0e-3, 1.0e-9, 1.0e-5, 1.0e-8,
                                 1.0e-8])
INCLINATION_FIRST_STEP, INCLINATION_SMALLEST_STEP = np.radians(2.0), np.radians(1e-3)
Z_AXIS = np.array([0.0, 0.0, 1.0])


def _rotation_residual(final, axis):
    """l_r . (a x r) + l_v . (a x v) over |l_r||r| + |l_v||v|: the costates' component
    along the rotation of the final state about axis a (3, n), made dimensionless."""
    r, v, lr, lv = final[R], final[VEL], final[L_R], final[L_V]
    moment = (np.sum(lr * np.cross(axis, r, axis=0), axis=0)
              + np.sum(lv * np.cross(axis, v, axis=0), axis=0))
    return moment / (np.linalg.norm(lr, axis=0) * np.linalg.norm(r, axis=0)
                     + np.linalg.norm(lv, axis=0) * np.linalg.norm(v, axis=0))


def planar_state(r, v):
    """(x, h, V, gamma) of the planar model for the inertial state r, v (x = 0)."""
    radius, speed = np.linalg.norm(r), np.linalg.norm(v)
    return 0.0, radius - EARTH_RADIUS, speed, float(np.arcsin(r @ v / (radius * speed)))


def costates_from_planar(r, v, planar_costates):
    """(l_r, l_v) of the in-plane state r, v from the planar costates (lh, lV, lg)."""
    lh, lv, lg = planar_costates
    radius, speed = np.linalg.norm(r), np.linalg.norm(v)
    sin_g = r @ v / (radius * speed)
    cos_g = np.sqrt(1.0 - sin_g**2)
    dgamma_dr = (v / (radius * speed) - sin_g * r / radius**2) / cos_g
    dgamma_dv = (r / (radius * speed) - sin_g * v / speed**2) / cos_g
    return np.concatenate((lh * r / radius + lg * dgamma_dr, lv * v / speed + lg * dgamma_dv))


def plane_inclination(r, v):
    """Inclination (rad) of the plane of r and v."""
    momentum = np.cross(r, v)
    return float(np.arccos(np.clip(momentum[2] / np.linalg.norm(momentum), -1.0, 1.0)))


class FreeFlight3D(ShootingProblem):
    """The three-dimensional PMP free flight of a vehicle from a start state."""

    costates, costate_blocks, rows, q_row = 6, ((0, 3), (3, 6)), SIZE_3D, Q_3D

    def __init__(self, vehicle, start, first_stage, coast, target):
        """start = (r, v) (6,) inertial at the ignition of stage index `first_stage`;
        target = (perigee altitude m, perigee speed m/s, inclination rad)."""
        super().__init__(vehicle, coast, first_stage, target)
        self.vehicle, self.first_stage = vehicle, first_stage
        self.start = np.asarray(start, dtype=float)
        inclination = self.target[2]
        self.equatorial = min(inclination, np.pi - inclination) < EQUATORIAL
        self.residual_scale = EQUATORIAL_SCALE if self.equatorial else RESIDUAL_SCALE
        self.tolerance = EQUATORIAL_TOLERANCE if self.equatorial else TOLERANCE

    def initial_vectors(self, z):
        y = np.empty((SIZE_3D, z.shape[1]))
        y[:6] = self.start[:, None]
        y[6:12] = z[:6]
        y[Q_3D] = 0.0
        return y

    def hamiltonian(self, y, thrust_acc):
        return hamiltonian_3d(y, thrust_acc)

    @staticmethod
    def radius_speed_gamma(states):
        """(radius, speed, flight-path angle) of states (rows, n), inertial."""
        radius = np.linalg.norm(states[R], axis=0)
        speed = np.linalg.norm(states[VEL], axis=0)
        return radius, speed, np.arcsin(np.clip(np.sum(states[R] * states[VEL], axis=0)
                                                / (radius * speed), -1.0, 1.0))

    def integrate(self, arc, y, duration, steps, history):
        return integrate_free_flight(y, duration, arc.mass, arc.mass_flow, arc.thrust,
                                     MASS_FLOOR * arc.mass, steps, history, FREE_FLIGHT_3D)

    def terminal(self, final):
        """The six scaled terminal conditions of final vectors (13, n)."""
        r, v = final[R], final[VEL]
        radius, speed = np.linalg.norm(r, axis=0), np.linalg.norm(v, axis=0)
        altitude, perigee_speed, inclination = self.target
        z_axis = np.repeat(Z_AXIS[:, None], final.shape[1], axis=1)
        if self.equatorial:
            rows = [radius - EARTH_RADIUS - altitude, np.sum(r * v, axis=0) / (radius * speed),
                    speed - perigee_speed, r[2], _rotation_residual(final, z_axis), v[2]]
        else:
            momentum = np.cross(r, v, axis=0)
            normal = momentum / np.linalg.norm(momentum, axis=0)
            rows = [radius - EARTH_RADIUS - altitude, np.sum(r * v, axis=0) / (radius * speed),
                    speed - perigee_speed, normal[2] - np.cos(inclination),
                    _rotation_residual(final, z_axis), _rotation_residual(final, normal)]
        return np.vstack(rows) / self.residual_scale[:, None]

    def with_target(self, target):
        """The same problem aimed at another target."""
        return FreeFlight3D(self.vehicle, self.start, self.first_stage, self.coast, target)

    def cold_solve(self, seed, attempts):
        """(z, converged) of the problem without coast, from nothing: the planar problem
        in the start state's plane (swarm and Newton, `attempts` seeds from `seed`), mapped
        to three dimensions, then continuation in the inclination to the target."""
        if self.coast:
            raise ValueError("cold_solve solves the problem without coast; see coast_from")
        r, v = self.start[:3], self.start[3:]
        altitude, speed, inclination = self.target
        planar = FreeFlight(self.vehicle, planar_state(r, v), self.first_stage, False,
                            (altitude, speed, 0.0))
        for attempt in range(attempts):
            z, _, converged = planar.refine(planar.search(seed + attempt))
            if converged:
                break
        self.integrations += planar.integrations
        if not converged:
            return np.concatenate((np.zeros(6), z[3:])), False
        z = np.concatenate((costates_from_planar(r, v, z[:3]), z[3:]))
        start_inclination = plane_inclination(r, v)
        if self.equatorial and min(start_inclination, np.pi - start_inclination) < EQUATORIAL:
            return self.refine(z)[::2]
        return self._continue_inclination(z, start_inclination, inclination)

    def _continue_inclination(self, z, start, end):
        """(z, converged) at inclination `end` (rad) from the solution z at `start`: steps
        that double after a solve and halve after a failure, with a secant predictor."""
        done, step, path = 0.0, INCLINATION_FIRST_STEP / max(abs(end - start), 1e-12), []
        problem = self.with_target((*self.target[:2], start))
        z, _, converged = problem.refine(z)
        path.append((0.0, z))
        self.integrations += problem.integrations
        while converged and done < 1.0:
            s = min(done + step, 1.0)
            guess = path[-1][1]
            if len(path) > 1:
                (s0, z0), (s1, z1) = path[-2], path[-1]
                guess = z1 + (z1 - z0) * (s - s1) / (s1 - s0)
            problem = self if s == 1.0 else self.with_target(
                (*self.target[:2], (1.0 - s) * start + s * end))
            trial, _, ok = problem.refine(guess)
            if problem is not self:
                self.integrations += problem.integrations
            if ok:
                done, step = s, 2.0 * step
                path.append((s, trial))
            else:
                step /= 2.0
                if step * abs(end - start) < INCLINATION_SMALLEST_STEP:
                    return path[-1][1], False
        return path[-1][1], converged and done == 1.0
