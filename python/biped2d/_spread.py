"""Runs a list of jobs here or as Ray tasks, a chunk each, and joins the answers in order.

Every run is deterministic, so the answers are the same, bit for bit, wherever they ran.
"""

import os
import pathlib


def source(scenario):
    """A scenario (a path or TOML text) as (name, text, folder its paths are relative to)."""
    text = str(scenario)
    if "\n" not in text and pathlib.Path(text).is_file():
        path = pathlib.Path(text).resolve()
        return str(scenario), path.read_text(), str(path.parent)
    return "<scenario text>", text, "."


def spread(run, shared, jobs, *, ray=None, chunks=None):
    """``run(shared, chunk)`` over chunks of ``jobs``, answers joined in order: in this process
    when ``ray`` is None or False; else as Ray tasks on a local Ray (``ray=True``, started if
    none is running) or the cluster at the address ``ray``, in ``chunks`` chunks (4 per CPU of
    the cluster by default). ``run`` must be importable on the workers."""
    if ray is None or ray is False:
        return run(shared, jobs)
    import ray as ray_lib

    if not ray_lib.is_initialized():
        ray_lib.init(address=None if ray is True else ray, include_dashboard=False,
                     log_to_driver=False)
    cpus = int(ray_lib.cluster_resources().get("CPU", os.cpu_count() or 1))
    n = max(1, min(len(jobs), chunks or 4 * cpus))
    size = -(-len(jobs) // n)
    task = ray_lib.remote(run)
    shared_ref = ray_lib.put(shared)
    pending = [task.remote(shared_ref, jobs[i:i + size]) for i in range(0, len(jobs), size)]
    return [answer for chunk in ray_lib.get(pending) for answer in chunk]
