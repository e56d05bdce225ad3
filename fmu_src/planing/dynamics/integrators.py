"""Time-marching integrators (seed Appendix B.8), compiled, generic over the right-hand side.

The right-hand side is the body's ``rhs(t, y, ydot, m)`` (m: the compiled :data:`Body`), with
``record_evaluated`` and ``valid`` (planing.dynamics.eom), called as module globals: passing compiled
functions as arguments, or closing over them, makes numba recompile in every process (their
cache keys change), while module-level functions are cached on disk once.  They are generic
over the body: a body with another section law or other DoFs is another type of ``m``, for
which numba compiles (and caches) its own specialisation; nothing here changes.
Methods, selected by name through :data:`METHODS`:

``pce``   Euler predictor-corrector (Heun / modified Euler, B.8.3), order 2, 2 evaluations/step.
``pca``   Adams-Bashforth-Moulton predictor-corrector, 4th order, PECE (2 evaluations/step),
          started by RK4.
``rk4``   classical Runge-Kutta, order 4 (B.8.4).
``rkm``   Runge-Kutta-Merson (B.8.5, Zarnick's), order 4 with the Merson error estimate
          ``E = (2 k1 - 9 k3 + 8 k4 - k5)/30``; with tol > 0 the step is halved until the scaled
          error is below tol (and doubled back when it is 32 times smaller), Zarnick's scheme.
``rkf45`` Runge-Kutta-Fehlberg 4(5) (B.8.6), advancing with the 5th-order solution (local
          extrapolation), error = |y5 - y4|; the same step-halving driver as rkm when tol > 0.

The step loop allocates nothing; scratch is allocated once per call of :func:`march`.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit
from numba.extending import overload

from ..kernel.fast import FAST

from .eom import record_evaluated, rhs, valid
from ..kernel.layout import METHODS, PCA, PCE, RK4, RKF45, RKM, kernel_tuple  # noqa: F401 (METHODS handed on)

# Each method is a type of its own for the compiled march (an instance carries its code): numba
# compiles march once per method a run uses, with only that method's steps in it.  A method code
# branched on at run time compiled all five into every march, about half of a first compile.
Pce, Pca, Rk4, Rkm, Rkf45 = (kernel_tuple(n, ["code"], __name__) for n in ("Pce", "Pca", "Rk4", "Rkm", "Rkf45"))
_KINDS = {PCE: Pce, PCA: Pca, RK4: Rk4, RKM: Rkm, RKF45: Rkf45}


def integrator(code: int):
    """The compiled march's argument for a method code of :data:`METHODS`."""
    return _KINDS[code](code)
ORDER = {"pce": 2, "pca": 4, "rk4": 4, "rkm": 4, "rkf45": 5}

ATOL = 1e-9  # absolute floor of the error scaling of the adaptive methods

# march status codes
OK = 0
NOT_FINITE = 1
INVALID = 2  # the model's own validity check (see the valid function's codes)


@njit(cache=True, fastmath=FAST, inline="always")
def _axpy(out, y, dt, k, c):
    for i in range(y.size):
        out[i] = y[i] + dt * c * k[i]


@njit(cache=True, fastmath=FAST, inline="always")
def step_pce(m, t, y, dt, s):
    """Heun's step; s[0] holds k1 = f(t, y) (the march's first stage)."""
    k1, k2, yt = s[0], s[1], s[2]
    _axpy(yt, y, dt, k1, 1.0)
    rhs(t + dt, yt, k2, m)
    for i in range(y.size):
        y[i] += 0.5 * dt * (k1[i] + k2[i])


@njit(cache=True, fastmath=FAST, inline="always")
def step_rk4(m, t, y, dt, s):
    """The classical Runge-Kutta step; s[0] holds k1 = f(t, y)."""
    k1, k2, k3, k4, yt = s[0], s[1], s[2], s[3], s[6]
    _axpy(yt, y, dt, k1, 0.5)
    rhs(t + 0.5 * dt, yt, k2, m)
    _axpy(yt, y, dt, k2, 0.5)
    rhs(t + 0.5 * dt, yt, k3, m)
    _axpy(yt, y, dt, k3, 1.0)
    rhs(t + dt, yt, k4, m)
    for i in range(y.size):
        y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@njit(cache=True, fastmath=FAST, inline="always")
def _err_norm(e, y, tol):
    err = 0.0
    for i in range(y.size):
        sc = ATOL + tol * abs(y[i])
        r = abs(e[i]) / sc
        if r > err:
            err = r
    return err


@njit(cache=True, fastmath=FAST, inline="always")
def try_rkm(m, t, y, dt, s, ynew, tol):
    """One Merson step from (t, y) into ynew (s[0] holds k1 = f(t, y)); returns the scaled
    error estimate."""
    k1, k2, k3, k4, k5, yt = s[0], s[1], s[2], s[3], s[4], s[6]
    h = dt
    for i in range(y.size):
        yt[i] = y[i] + h * k1[i] / 3.0
    rhs(t + h / 3.0, yt, k2, m)
    for i in range(y.size):
        yt[i] = y[i] + h * (k1[i] + k2[i]) / 6.0
    rhs(t + h / 3.0, yt, k3, m)
    for i in range(y.size):
        yt[i] = y[i] + h * (k1[i] + 3.0 * k3[i]) / 8.0
    rhs(t + 0.5 * h, yt, k4, m)
    for i in range(y.size):
        yt[i] = y[i] + h * (0.5 * k1[i] - 1.5 * k3[i] + 2.0 * k4[i])
    rhs(t + h, yt, k5, m)
    for i in range(y.size):
        ynew[i] = y[i] + h * (k1[i] + 4.0 * k4[i] + k5[i]) / 6.0
        yt[i] = h * (2.0 * k1[i] - 9.0 * k3[i] + 8.0 * k4[i] - k5[i]) / 30.0
    return _err_norm(yt, ynew, tol if tol > 0 else 1.0)


@njit(cache=True, fastmath=FAST, inline="always")
def try_rkf45(m, t, y, dt, s, ynew, tol):
    """One Fehlberg 4(5) step into ynew (5th-order solution; s[0] holds k1 = f(t, y)); returns
    the scaled error."""
    k1, k2, k3, k4, k5, k6, yt = s[0], s[1], s[2], s[3], s[4], s[5], s[6]
    h = dt
    for i in range(y.size):
        yt[i] = y[i] + h * k1[i] / 4.0
    rhs(t + h / 4.0, yt, k2, m)
    for i in range(y.size):
        yt[i] = y[i] + h * (3.0 * k1[i] + 9.0 * k2[i]) / 32.0
    rhs(t + 3.0 * h / 8.0, yt, k3, m)
    for i in range(y.size):
        yt[i] = y[i] + h * (1932.0 * k1[i] - 7200.0 * k2[i] + 7296.0 * k3[i]) / 2197.0
    rhs(t + 12.0 * h / 13.0, yt, k4, m)
    for i in range(y.size):
        yt[i] = y[i] + h * (439.0 / 216.0 * k1[i] - 8.0 * k2[i] + 3680.0 / 513.0 * k3[i] - 845.0 / 4104.0 * k4[i])
    rhs(t + h, yt, k5, m)
    for i in range(y.size):
        yt[i] = y[i] + h * (-8.0 / 27.0 * k1[i] + 2.0 * k2[i] - 3544.0 / 2565.0 * k3[i]
                            + 1859.0 / 4104.0 * k4[i] - 11.0 / 40.0 * k5[i])
    rhs(t + 0.5 * h, yt, k6, m)
    for i in range(y.size):
        y5 = y[i] + h * (16.0 / 135.0 * k1[i] + 6656.0 / 12825.0 * k3[i] + 28561.0 / 56430.0 * k4[i]
                         - 9.0 / 50.0 * k5[i] + 2.0 / 55.0 * k6[i])
        y4 = y[i] + h * (25.0 / 216.0 * k1[i] + 1408.0 / 2565.0 * k3[i] + 2197.0 / 4104.0 * k4[i]
                         - 0.2 * k5[i])
        ynew[i] = y5
        yt[i] = y5 - y4
    return _err_norm(yt, ynew, tol if tol > 0 else 1.0)


@njit(cache=True, fastmath=FAST, inline="always")
def step_embedded(m, t, y, dt, s, tol, which, counter):
    """Advance y by dt with an embedded method (s[0] holds k1 = f(t, y)); with tol > 0
    subdivide by halving (Zarnick).

    counter[0] accumulates the sub-steps taken, counter[1] the rejected attempts.
    """
    ynew = s[7]
    if tol <= 0.0:
        if which == RKM:
            try_rkm(m, t, y, dt, s, ynew, tol)
        else:
            try_rkf45(m, t, y, dt, s, ynew, tol)
        for i in range(y.size):
            y[i] = ynew[i]
        counter[0] += 1
        return
    t_end = t + dt
    h = dt
    hmin = dt / 1024.0
    first = True
    while t < t_end - 1e-12 * dt:
        if t + h > t_end:
            h = t_end - t
        if not first:
            rhs(t, y, s[0], m)
        first = False
        if which == RKM:
            err = try_rkm(m, t, y, h, s, ynew, tol)
        else:
            err = try_rkf45(m, t, y, h, s, ynew, tol)
        if err <= 1.0 or h <= hmin:
            for i in range(y.size):
                y[i] = ynew[i]
            t += h
            counter[0] += 1
            if err < 1.0 / 32.0 and h < dt:
                h *= 2.0
        else:
            h *= 0.5
            counter[1] += 1


@njit(cache=True, fastmath=FAST, inline="always")
def step_pca(m, t, y, dt, s, hist, nhist):
    """Adams-Bashforth-Moulton 4 (PECE).  hist[0..3] hold f_n, f_{n-1}, f_{n-2}, f_{n-3};
    nhist[0] counts the valid entries (restart: set it to 0).  RK4 starts the history."""
    if nhist[0] == 0:
        rhs(t, y, hist[0], m)
        nhist[0] = 1
    if nhist[0] < 4:
        rhs(t, y, s[0], m)
        step_rk4(m, t, y, dt, s)
        for j in range(3, 0, -1):
            hist[j, :] = hist[j - 1, :]
        rhs(t + dt, y, hist[0], m)
        nhist[0] += 1
        return
    yp, fp = s[6], s[5]
    for i in range(y.size):
        yp[i] = y[i] + dt / 24.0 * (55.0 * hist[0, i] - 59.0 * hist[1, i] + 37.0 * hist[2, i] - 9.0 * hist[3, i])
    rhs(t + dt, yp, fp, m)
    for i in range(y.size):
        y[i] += dt / 24.0 * (9.0 * fp[i] + 19.0 * hist[0, i] - 5.0 * hist[1, i] + hist[2, i])
    for j in range(3, 0, -1):
        hist[j, :] = hist[j - 1, :]
    rhs(t + dt, y, hist[0], m)


def step(m, method, t, y, dt, s, tol, hist, nhist, counter):  # pragma: no cover - compiled
    """Advance (t, y) by one nominal step dt with the method (an :func:`integrator`); for every
    method but pca, s[0] holds k1 = f(t, y), made by :func:`march`.  Compiled callers
    dispatch on the method's type."""
    raise TypeError("step is called from compiled code only")


_JIT = {"cache": True, "fastmath": FAST}


@overload(step, jit_options=_JIT)
def _step(m, method, t, y, dt, s, tol, hist, nhist, counter):
    kind = getattr(method, "instance_class", None)
    if kind is Pce:
        def step_with_pce(m, method, t, y, dt, s, tol, hist, nhist, counter):
            step_pce(m, t, y, dt, s)
            counter[0] += 1
        return step_with_pce
    if kind is Pca:
        def step_with_pca(m, method, t, y, dt, s, tol, hist, nhist, counter):
            step_pca(m, t, y, dt, s, hist, nhist)
            counter[0] += 1
        return step_with_pca
    if kind is Rk4:
        def step_with_rk4(m, method, t, y, dt, s, tol, hist, nhist, counter):
            step_rk4(m, t, y, dt, s)
            counter[0] += 1
        return step_with_rk4
    if kind is Rkm or kind is Rkf45:
        def step_with_embedded(m, method, t, y, dt, s, tol, hist, nhist, counter):
            step_embedded(m, t, y, dt, s, tol, method.code, counter)
        return step_with_embedded
    return None


@njit(cache=True, fastmath=FAST)
def march(m, method, t0, y, dt, n_steps, tol, rec_every, rec, hist, nhist, counter, rec_first=True):
    """March n_steps of dt from (t0, y) in place with the method (an :func:`integrator`),
    recording every rec_every steps.

    A record row is made at t0 (unless rec_first is False) and after every rec_every-th step;
    ``valid(t, y, m)`` returns 0 when the state is inside the model's validity, else a code.
    The first stage k1 = f(t, y) of a step is made here, at one place, and a record at (t, y)
    copies it and the loads that evaluation left (:func:`record_evaluated`): the record makes no
    evaluation the step uses, so recording cannot change the march, bit for bit, whatever the
    compiler inlined where.  The record after the last step makes an evaluation of its own (a
    next march makes its own first stage), and so does a record of pca's.
    Scratch is allocated here, once, before the step loop.
    Returns (status, steps done, code): status OK, NOT_FINITE or INVALID.
    """
    ny = y.size
    s = np.zeros((8, ny))
    t = t0
    irec = 0
    for n in range(n_steps):
        made = method.code != PCA   # pca starts from its history: no first stage
        if made:
            rhs(t, y, s[0], m)
        if rec_every > 0 and irec < rec.shape[0] and ((n == 0 and rec_first) or (n > 0 and n % rec_every == 0)):
            if not made:     # (pca: an evaluation of the record's own, s[0] is scratch to it)
                rhs(t, y, s[0], m)
            record_evaluated(t, y, s[0], m, rec[irec])
            irec += 1
        step(m, method, t, y, dt, s, tol, hist, nhist, counter)
        t = t0 + (n + 1) * dt
        for i in range(ny):
            if not math.isfinite(y[i]):
                return NOT_FINITE, n + 1, 0
        code = valid(t, y, m)
        if code != 0:
            return INVALID, n + 1, code
    if (rec_every > 0 and irec < rec.shape[0] and n_steps % rec_every == 0
            and (n_steps > 0 or rec_first)):
        rhs(t, y, s[0], m)
        record_evaluated(t, y, s[0], m, rec[irec])
    return OK, n_steps, 0


def new_integrator_state(ny: int):
    """Integrator state carried between marches: multistep history (4 x ny), its count, and the
    counters (sub-steps taken, rejected attempts)."""
    return np.zeros((4, ny)), np.zeros(1, dtype=np.int64), np.zeros(2, dtype=np.int64)
