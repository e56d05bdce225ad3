"""Physical constants, unit conversions at the edges, and the named limits of the model's validity."""
from __future__ import annotations

import math

G_STANDARD = 9.80665          # m/s^2, standard gravity (a body file may give its own)
KNOT = 1852.0 / 3600.0        # m/s
FOOT = 0.3048                 # m

# Pitch beyond which the small-angle strip model (hull or fuselage) is left (a run stops there):
# 0.6 rad = 34.4 deg.
PITCH_LIMIT = 0.6

# The fastest forward speed of a ditching (m/s): a touchdown at up to ~290 kn; the seed's cases run at
# 10-65 m/s.  A free run that goes faster (a thrust or force beyond a ditching's) stops there.
DITCHING_MAX_SPEED = 150.0
# The forward speed (m/s) at or below which a ditching's run-out counts as stopped, unless the
# scenario gives its own ([motion] stop_speed of a free ditching, [cosim] stop_speed).
DEFAULT_STOP_SPEED = 0.5


def speed_from_v_over_sqrtL(v: float, length: float) -> float:
    """Froude-type speed coefficient V/sqrt(L) in knot/ft^0.5 (length in m) -> speed in m/s."""
    return v * math.sqrt(length / FOOT) * KNOT


def v_over_sqrtL(speed, length: float):
    """Speed in m/s -> V/sqrt(L) in knot/ft^0.5 (length in m)."""
    return speed / KNOT / math.sqrt(length / FOOT)
