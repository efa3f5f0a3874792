"""Equations of motion, costate equations and optimal steering of the ascent (DESIGN.md).

Point mass in a vertical plane over a spherical, non-rotating Earth, no lift:

    V'     = T/m cos(a) - D/m - g sin(gamma)
    gamma' = [-(g - V^2/r) cos(gamma) + T/m sin(a)] / V
    x'     = Re/r V cos(gamma)
    h'     = V sin(gamma),          r = Re + h, g = mu / r^2.

In free flight (drag neglected, vacuum thrust) the Hamiltonian is
H = lh h' + lV V' + lg gamma' (lx = 0, x being absent from the right-hand sides); its
costate equations lambda' = -dH/dstate are `costate_rates`, and the steering that
minimises H is `optimal_steering`. Every function is vectorised: its arguments may be
arrays of any common shape (one element per trajectory of a swarm).
"""

import numpy as np

from components.constants import EARTH_MU, EARTH_RADIUS, SIDEREAL_DAY  # noqa: F401 (API)

# Rows of the free-flight vector: x, h, V, gamma, the costates lh, lV, lg, and Q, the
# integral of (T/m)^2 |(lV, lg/V)|, from which the mass costate follows (see free_flight).
X, H, V, GAMMA, LH, LV, LG, Q = range(8)
FREE_FLIGHT_SIZE = 8


def local_gravity(h, mu=EARTH_MU):
    """Gravitational acceleration (m/s^2) at altitude h (m)."""
    return mu / (EARTH_RADIUS + h) ** 2


def circular_speed(h, mu=EARTH_MU):
    """Speed (m/s) of a circular orbit at altitude h (m), inertial frame."""
    return np.sqrt(mu / (EARTH_RADIUS + h))


def state_rates(h, speed, gamma, thrust_acc, drag_acc, cos_a, sin_a, mu=EARTH_MU):
    """Time derivatives (x', h', V', gamma') for thrust and drag per unit mass (m/s^2)."""
    r = EARTH_RADIUS + h
    g = mu / r**2
    sin_g, cos_g = np.sin(gamma), np.cos(gamma)
    return (EARTH_RADIUS / r * speed * cos_g,
            speed * sin_g,
            thrust_acc * cos_a - drag_acc - g * sin_g,
            (-(g - speed**2 / r) * cos_g + thrust_acc * sin_a) / speed)


def optimal_steering(speed, lv, lg):
    """cos and sin of the thrust angle that minimises H: (cos a, sin a) = -(lV, lg/V)/s."""
    lg_v = lg / speed
    s = np.sqrt(lv**2 + lg_v**2)
    return -lv / s, -lg_v / s


def costate_rates(h, speed, gamma, lh, lv, lg, thrust_acc, sin_a, mu=EARTH_MU):
    """Time derivatives (lh', lV', lg') of the free-flight costates."""
    r = EARTH_RADIUS + h
    g = mu / r**2
    sin_g, cos_g = np.sin(gamma), np.cos(gamma)
    dlh = -lv * 2.0 * g / r * sin_g - lg * (2.0 * g / (r * speed) - speed / r**2) * cos_g
    dlv = -lh * sin_g - lg * ((g / speed**2 + 1.0 / r) * cos_g - thrust_acc * sin_a / speed**2)
    dlg = -lh * speed * cos_g + lv * g * cos_g - lg * (g / speed - speed / r) * sin_g
    return dlh, dlv, dlg


def hamiltonian(h, speed, gamma, lh, lv, lg, thrust_acc, cos_a, sin_a, mu=EARTH_MU):
    """H = lh h' + lV V' + lg gamma' of free flight (no drag)."""
    _, dh, dv, dgamma = state_rates(h, speed, gamma, thrust_acc, 0.0, cos_a, sin_a, mu)
    return lh * dh + lv * dv + lg * dgamma


def mass_costate_rate(speed, lv, lg, thrust_acc):
    """Rate of Q: (T/m)^2 s, s = |(lV, lg/V)|. The mass costate obeys lm' = -T s / m^2."""
    return thrust_acc**2 * np.sqrt(lv**2 + (lg / speed) ** 2)


def free_flight_rates(y, thrust_acc, mu=EARTH_MU):
    """Rates of the free-flight vector y (rows X..Q) under optimal steering."""
    speed, lv, lg = y[V], y[LV], y[LG]
    cos_a, sin_a = optimal_steering(speed, lv, lg)
    motion = state_rates(y[H], speed, y[GAMMA], thrust_acc, 0.0, cos_a, sin_a, mu)
    adjoint = costate_rates(y[H], speed, y[GAMMA], y[LH], lv, lg, thrust_acc, sin_a, mu)
    quadrature = mass_costate_rate(speed, lv, lg, thrust_acc)
    return np.stack(motion + adjoint + (quadrature * np.ones_like(speed),))


def free_flight_hamiltonian(y, thrust_acc, mu=EARTH_MU):
    """H of the free-flight vector y under optimal steering."""
    cos_a, sin_a = optimal_steering(y[V], y[LV], y[LG])
    return hamiltonian(y[H], y[V], y[GAMMA], y[LH], y[LV], y[LG], thrust_acc, cos_a, sin_a, mu)


def rk4(rates, y0, duration, steps, history=False):
    """Integrate y' = rates(tau, y) over tau in [0, duration] with fixed-step RK4.

    y0 has shape (k, n) for n trajectories; duration has shape (n,) (each trajectory its
    own step, so the result is a smooth function of the duration). Returns y at the end,
    or with history=True the array (steps + 1, k, n) of every step.
    """
    dt = np.asarray(duration, dtype=float) / steps
    y = np.array(y0, dtype=float)
    record = [y] if history else None
    for i in range(steps):
        tau = i * dt
        k1 = rates(tau, y)
        k2 = rates(tau + 0.5 * dt, y + 0.5 * dt * k1)
        k3 = rates(tau + 0.5 * dt, y + 0.5 * dt * k2)
        k4 = rates(tau + dt, y + dt * k3)
        y = y + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if history:
            record.append(y)
    return np.stack(record) if history else y
