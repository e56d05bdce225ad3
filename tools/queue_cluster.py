"""A Dask cluster of batch jobs on an HPC queue, for the project's sweeps (``planing verify`` and
``planing run`` with ``--scheduler``), through dask-jobqueue (``pip install dask-jobqueue``, or the
project's ``hpc`` extra).

    .venv/bin/python tools/queue_cluster.py slurm --jobs 4 --cores 8 --memory 16GB --walltime 02:00:00

starts a Dask scheduler here (a login node), submits ``--jobs`` batch jobs of ``--cores`` worker
processes each (one thread per process: a case holds the GIL), prints the scheduler's address and
its dashboard, writes the address to ``--address-file`` (whole: a temporary name, then renamed) and
keeps the cluster up until Ctrl-C, SIGTERM or ``--lifetime`` seconds; its jobs are cancelled when
it ends.  The workers run this checkout's Python (``--python``, by default the one running this),
so the compute nodes must see the checkout at the same path, as on a cluster's shared home.
``--job-script`` prints the batch script a job would run and submits nothing.
``pbs`` does the same on PBS/Torque; ``local`` runs the same job scripts as local processes
(dask-jobqueue's own stand-in for a queue: the recipe tried without one).
"""
from __future__ import annotations

import argparse
import signal
import sys
import threading
from pathlib import Path

SYSTEMS = ("slurm", "pbs", "local")


def _cluster(a):
    try:
        import dask_jobqueue
        from dask_jobqueue.local import LocalCluster
    except ImportError:
        sys.exit("queue_cluster: needs dask-jobqueue: .venv/bin/pip install dask-jobqueue (or the project's [hpc] extra)")
    job = {"cores": a.cores, "processes": a.cores, "memory": a.memory, "python": a.python,
           "walltime": a.walltime, "queue": a.queue, "account": a.account,
           "scheduler_options": {"port": a.port, "dashboard_address": f":{a.dashboard_port}"}}
    if a.system == "local":            # (no queue: its job scripts run as local processes)
        for k in ("walltime", "queue", "account"):
            job.pop(k)
        return LocalCluster(**job)
    if a.system == "pbs":
        return dask_jobqueue.PBSCluster(resource_spec=f"select=1:ncpus={a.cores}:mem={a.memory}", **job)
    return dask_jobqueue.SLURMCluster(**job)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="queue_cluster", description=__doc__.split("\n\n")[0])
    ap.add_argument("system", choices=SYSTEMS, help="the batch system: slurm, pbs, or local (no queue)")
    ap.add_argument("--jobs", type=int, default=2, help="batch jobs to submit (default 2)")
    ap.add_argument("--cores", type=int, default=1, help="cores (one worker process each) per job (default 1)")
    ap.add_argument("--memory", default="2GB", help="memory per job (default 2GB; about 0.5 GB per worker is used)")
    ap.add_argument("--walltime", default="01:00:00", help="each job's wall-time limit (default 01:00:00)")
    ap.add_argument("--queue", help="the queue or partition (default the system's)")
    ap.add_argument("--account", help="the account or project to charge")
    ap.add_argument("--python", default=sys.executable, help="the Python that runs the workers (default this one)")
    ap.add_argument("--port", type=int, default=8786, help="the scheduler's port (default 8786; 0: any free one)")
    ap.add_argument("--dashboard-port", type=int, default=8787, help="the dashboard's port (default 8787; 0: any)")
    ap.add_argument("--address-file", type=Path, help="write the scheduler's address here")
    ap.add_argument("--lifetime", type=float, default=86400.0, help="end after this many seconds (default a day)")
    ap.add_argument("--job-script", action="store_true", help="print the batch script a job would run, submit nothing")
    a = ap.parse_args(argv)
    for name, v, lo, hi in (("--jobs", a.jobs, 1, 1000), ("--cores", a.cores, 1, 256), ("--port", a.port, 0, 65535),
                            ("--dashboard-port", a.dashboard_port, 0, 65535)):
        if not lo <= v <= hi:
            ap.error(f"{name} {v}: must be an integer in [{lo}, {hi}]")
    if not 1.0 <= a.lifetime <= 30 * 86400.0:
        ap.error(f"--lifetime {a.lifetime!r}: must be in [1, 2592000] s")
    if a.address_file is not None and not a.address_file.parent.is_dir():
        ap.error(f"--address-file {a.address_file}: its folder does not exist")
    done = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: done.set())
    with _cluster(a) as cluster:
        if a.job_script:
            print(cluster.job_script())
            return 0
        cluster.scale(jobs=a.jobs)
        if a.address_file is not None:        # (before the lines below: who reads them finds the file)
            from planing.app.outputs import write_text_whole
            write_text_whole(a.address_file, cluster.scheduler_address + "\n")
        print(f"scheduler {cluster.scheduler_address}", flush=True)
        print(f"dashboard {cluster.dashboard_link}", flush=True)
        print(f"run: .venv/bin/planing verify SCENARIO --scheduler {cluster.scheduler_address}  (Ctrl-C here ends "
              f"the cluster and its {a.jobs} job{'s' if a.jobs > 1 else ''})", flush=True)
        done.wait(a.lifetime)
    return 0


if __name__ == "__main__":
    sys.exit(main())
