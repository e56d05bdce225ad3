"""Time-marching integrators (seed Appendix B.8), compiled, generic over the right-hand side.

The right-hand side is the body's ``rhs(t, y, ydot, m)`` (m: the compiled :data:`Body`), with
``record_evaluated`` and ``valid`` (planing.core.dynamics.eom), called as module globals: passing compiled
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

The four Runge-Kutta methods are their Butcher tableaux (:data:`TABLEAUX`: nodes c, stage
coefficients a, weights b of the solution advanced, weights e of the error estimate), carried
by the compiled march's method argument (:func:`integrator`) as data; pca carries RK4's, its
starter.  So one compiled march serves every method, and its code holds one call of the
right-hand side per stage loop: a first compile is one march per body, whichever methods its
runs use (a method as a type of its own compiled a march per method, 4-12 s each).

The march allocates nothing: its scratch is the caller's (:func:`new_scratch`).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..kernel.fast import FAST

from .eom import record_evaluated, rhs, valid
from ..kernel.layout import METHODS, PCA, PCE, RK4, RKF45, RKM, kernel_tuple  # noqa: F401 (METHODS handed on)

ORDER = {"pce": 2, "pca": 4, "rk4": 4, "rkm": 4, "rkf45": 5}

ATOL = 1e-9  # absolute floor of the error scaling of the adaptive methods

# march status codes
OK = 0
NOT_FINITE = 1
INVALID = 2  # the model's own validity check (see the valid function's codes)

MAX_STAGES = 6   # rkf45's; the march's scratch holds the stages, the stage state and the new state


def _tableau(c, a, b, e=None):
    """A Butcher tableau as the march reads it: c[i] the node of stage i, a[i, :i] its
    coefficients on the earlier stages, b the weights of the solution advanced, e those of the
    error estimate (h sum e_j k_j; zeros for a method without one)."""
    n = len(c)
    A = np.zeros((MAX_STAGES, MAX_STAGES))
    for i, row in enumerate(a, start=1):
        A[i, :len(row)] = row
    pad = lambda v: np.array(list(v) + [0.0] * (MAX_STAGES - len(v)), dtype=float)    # noqa: E731
    return n, pad(c), A, pad(b), pad(e if e is not None else [])


_FEHLBERG_5 = [16 / 135, 0.0, 6656 / 12825, 28561 / 56430, -9 / 50, 2 / 55]    # rkf45's weights, 5th order
_FEHLBERG_4 = [25 / 216, 0.0, 1408 / 2565, 2197 / 4104, -1 / 5, 0.0]             # and 4th (its error estimate)

TABLEAUX = {
    # Heun: Euler's predictor, the trapezoidal corrector (B.8.3)
    PCE: _tableau([0.0, 1.0], [[1.0]], [0.5, 0.5]),
    # classical RK4 (B.8.4)
    RK4: _tableau([0.0, 0.5, 0.5, 1.0], [[0.5], [0.0, 0.5], [0.0, 0.0, 1.0]], [1 / 6, 1 / 3, 1 / 3, 1 / 6]),
    # Merson (B.8.5): y + h (k1 + 4 k4 + k5)/6, E = h (2 k1 - 9 k3 + 8 k4 - k5)/30
    RKM: _tableau([0.0, 1 / 3, 1 / 3, 0.5, 1.0],
                  [[1 / 3], [1 / 6, 1 / 6], [1 / 8, 0.0, 3 / 8], [0.5, 0.0, -1.5, 2.0]],
                  [1 / 6, 0.0, 0.0, 2 / 3, 1 / 6], [2 / 30, 0.0, -9 / 30, 8 / 30, -1 / 30]),
    # Fehlberg 4(5) (B.8.6): advanced with the 5th-order weights, E = y5 - y4
    RKF45: _tableau([0.0, 1 / 4, 3 / 8, 12 / 13, 1.0, 0.5],
                    [[1 / 4], [3 / 32, 9 / 32], [1932 / 2197, -7200 / 2197, 7296 / 2197],
                     [439 / 216, -8.0, 3680 / 513, -845 / 4104], [-8 / 27, 2.0, -3544 / 2565, 1859 / 4104, -11 / 40]],
                    _FEHLBERG_5, np.subtract(_FEHLBERG_5, _FEHLBERG_4)),
}
TABLEAUX[PCA] = TABLEAUX[RK4]    # pca's starter

Method = kernel_tuple("Method", ["code", "stages", "c", "a", "b", "e", "adaptive"], __name__)


def integrator(code: int) -> Method:
    """The compiled march's argument for a method code of :data:`METHODS`: its code, its
    tableau (:data:`TABLEAUX`) and whether it estimates its error (rkm, rkf45)."""
    n, c, a, b, e = TABLEAUX[code]
    return Method(code, n, c, a, b, e, bool(np.any(e != 0.0)))


def evaluations_per_step(name: str) -> int:
    """Right-hand-side evaluations of one fixed step of a method of :data:`METHODS`: its tableau's
    stages, the first made by the march (k1 = f(t, y)); pca's after its RK4 start, 2 (:func:`step_abm`:
    predict, evaluate, correct, evaluate)."""
    code = METHODS[name]
    return 2 if code == PCA else TABLEAUX[code][0]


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
def try_rk(m, method, t, y, h, s):
    """One explicit Runge-Kutta step of the method's tableau from (t, y) over h: s[0] holds
    k1 = f(t, y), the stages go to s[1:], the new state to s[7] and the error estimate
    h sum e_j k_j to s[6] (zeros for a method without one)."""
    ny = y.size
    yt, ynew = s[6], s[7]
    a, c, b, e = method.a, method.c, method.b, method.e
    for i in range(1, method.stages):
        for q in range(ny):
            acc = 0.0
            for j in range(i):
                acc += a[i, j] * s[j, q]
            yt[q] = y[q] + h * acc
        rhs(t + c[i] * h, yt, s[i], m)
    for q in range(ny):
        acc = 0.0
        err = 0.0
        for j in range(method.stages):
            acc += b[j] * s[j, q]
            err += e[j] * s[j, q]
        ynew[q] = y[q] + h * acc
        yt[q] = h * err


@njit(cache=True, fastmath=FAST, inline="always")
def step_rk(m, method, t, y, dt, s, tol, counter):
    """Advance y by dt with a Runge-Kutta method (s[0] holds k1 = f(t, y)).  A method with an
    error estimate and tol > 0 subdivides by halving (Zarnick): a step is retried at half its
    length until the scaled error is below tol (or h reaches dt/1024), and doubled back when
    it is 32 times smaller; otherwise the one step dt.  counter[0] accumulates the sub-steps
    taken, counter[1] the rejected attempts."""
    adaptive = method.adaptive and tol > 0.0
    ynew = s[7]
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
        try_rk(m, method, t, y, h, s)
        err = _err_norm(s[6], ynew, tol) if adaptive else 0.0
        if err <= 1.0 or h <= hmin:
            for i in range(y.size):
                y[i] = ynew[i]
            t += h
            counter[0] += 1
            if adaptive and err < 1.0 / 32.0 and h < dt:
                h *= 2.0
        else:
            h *= 0.5
            counter[1] += 1


@njit(cache=True, fastmath=FAST, inline="always")
def _shift_history(hist, ny):
    """f_n, f_{n-1}, f_{n-2} one place down (element by element: a slice assignment compiles
    numpy's shape-mismatch message, seconds of a first compile)."""
    for j in range(3, 0, -1):
        for i in range(ny):
            hist[j, i] = hist[j - 1, i]


@njit(cache=True, fastmath=FAST, inline="always")
def step_abm(m, t, y, dt, s, hist):
    """Adams-Bashforth-Moulton 4 (PECE), pca's step once hist[0..3] hold f_n, f_{n-1}, f_{n-2},
    f_{n-3}: predict, evaluate, correct, evaluate (into hist[0])."""
    ny = y.size
    yp, fp = s[6], s[5]
    for i in range(ny):
        yp[i] = y[i] + dt / 24.0 * (55.0 * hist[0, i] - 59.0 * hist[1, i] + 37.0 * hist[2, i] - 9.0 * hist[3, i])
    rhs(t + dt, yp, fp, m)
    for i in range(ny):
        y[i] += dt / 24.0 * (9.0 * fp[i] + 19.0 * hist[0, i] - 5.0 * hist[1, i] + hist[2, i])
    _shift_history(hist, ny)
    rhs(t + dt, y, hist[0], m)


@njit(cache=True, fastmath=FAST)
def march(m, method, t0, y, dt, n_steps, tol, rec_every, rec, hist, nhist, counter, s, rec_first=True):
    """March n_steps of dt from (t0, y) in place with the method (an :func:`integrator`),
    recording every rec_every steps.

    A record row is made at t0 (unless rec_first is False) and after every rec_every-th step;
    ``valid(t, y, m)`` returns 0 when the state is inside the model's validity, else a code.
    The first stage k1 = f(t, y) of a step is made here, at one place, and a record at (t, y)
    copies it and the loads that evaluation left (:func:`record_evaluated`): the record makes no
    evaluation the step uses, so recording cannot change the march, bit for bit, whatever the
    compiler inlined where.  The record after the last step makes an evaluation of its own (a
    next march makes its own first stage), and so does a record of pca's.
    ``s`` is the march's scratch (:func:`new_scratch`: the stages, the stage state and the new
    state), the caller's, so a march allocates nothing (an FMU marches every communication step).
    Returns (status, steps done, code): status OK, NOT_FINITE or INVALID.
    """
    ny = y.size
    t = t0
    irec = 0
    pca = method.code == PCA
    for n in range(n_steps):
        # pca: Adams-Bashforth-Moulton once its history holds 4 evaluations (nhist[0] counts them;
        # 0 restarts it), started by the Runge-Kutta step of its tableau (RK4)
        abm = pca and nhist[0] >= 4
        made = not abm     # the first stage k1 = f(t, y) of a Runge-Kutta step
        if made:
            rhs(t, y, s[0], m)
        if rec_every > 0 and irec < rec.shape[0] and ((n == 0 and rec_first) or (n > 0 and n % rec_every == 0)):
            if not made:     # (an evaluation of the record's own, s[0] is scratch to ABM)
                rhs(t, y, s[0], m)
            record_evaluated(t, y, s[0], m, rec[irec])
            irec += 1
        if abm:
            step_abm(m, t, y, dt, s, hist)
            counter[0] += 1
        else:
            if pca and nhist[0] == 0:
                for i in range(ny):
                    hist[0, i] = s[0, i]
                nhist[0] = 1
            step_rk(m, method, t, y, dt, s, tol, counter)
            if pca:
                _shift_history(hist, ny)
                rhs(t + dt, y, hist[0], m)
                nhist[0] += 1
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


def new_scratch(ny: int):
    """The march's scratch for a state of ny values: MAX_STAGES stages, the stage state (or the
    error estimate) and the new state, rows 0-5, 6 and 7 (its contents are not carried between
    marches)."""
    return np.zeros((MAX_STAGES + 2, ny))


def new_integrator_state(ny: int):
    """Integrator state carried between marches: multistep history (4 x ny), its count, and the
    counters (sub-steps taken, rejected attempts)."""
    return np.zeros((4, ny)), np.zeros(1, dtype=np.int64), np.zeros(2, dtype=np.int64)
