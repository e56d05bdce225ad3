"""The compiled core's ground floor: the positional layout of its arrays and DoFs (layout.py)
and the floating-point flags every compiled function shares (fast.py).  It imports nothing of the
physics, so the hydro stages and the dynamics above them both build on it."""
