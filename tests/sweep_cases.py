"""Case functions for the sweep tests, importable by spawned pool workers."""
import os
import threading


def hang_case(params):
    """Write this worker's pid into the test's FIFO, then wait forever (only its master's death
    ends it)."""
    with open(params["fifo"], "w") as f:
        f.write(f"{os.getpid()}\n")
    threading.Event().wait()
    return {"x": 0.0}
