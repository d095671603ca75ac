"""Many independent learning runs on all cores: compiled kernels (which release the GIL) on a
thread pool, chunk by chunk (each task's batch.py makes its runs a Job); each finished chunk is written atomically, so an interrupted sweep
resumes where it stopped and never leaves a half-written file."""
import dataclasses
import hashlib
import logging
import os
import sys
import time
from concurrent.futures import ThreadPoolExecutor, as_completed

import numba
import numpy as np

from ..io import atomic_json, atomic_save, atomic_write_text  # noqa: F401  (re-exported)


class Progress:
    """One self-overwriting line on stderr: runs done, rate, time left."""

    def __init__(self, total, label, stream=sys.stderr):
        self.total, self.label, self.stream = total, label, stream
        self.done = 0
        self.resumed = 0  # runs loaded from kept chunks: not counted in the rate
        from ..notice import compile_seconds
        self.t0, self.c0 = time.monotonic(), compile_seconds()
        self.tty = hasattr(stream, "isatty") and stream.isatty()
        self.last = 0.0

    def resume(self, n):
        self.done += n
        self.resumed += n

    def add(self, n):
        self.done += n
        now = time.monotonic()
        if now - self.last < (0.2 if self.tty else 10.0) and self.done < self.total:
            return
        self.last = now
        from ..notice import compile_seconds, compiling
        el = now - self.t0
        comp = compile_seconds() - self.c0  # the rate is the runs', not the compiler's
        new = self.done - self.resumed
        left = max(el - comp, 0.0) / new * (self.total - self.done) if new else float("nan")
        kept = f" ({self.resumed} resumed)" if self.resumed else ""
        msg = (f"{self.label}: {self.done}/{self.total} runs{kept}, {el:.0f} s elapsed"
               + (f" ({comp:.0f} s of it compiling)" if comp >= 1 else "")
               + (", compiling" if compiling() else f", ~{left:.0f} s left"))
        self.stream.write(("\r" + msg + "   ") if self.tty else msg + "\n")
        if self.tty and self.done >= self.total:
            self.stream.write("\n")
        self.stream.flush()


_ENTRIES = {}


def entry(dispatcher, args):
    """The compiled function for these arguments, the last one a literal (the shape code).
    Numba's dispatcher resolves a literal argument on its slow path, about 25 ms a call; the
    entry point found once per signature is called directly."""
    sig = tuple(numba.typeof(a) for a in args[:-1]) + (numba.types.literal(args[-1]),)
    fn = _ENTRIES.get((dispatcher, sig))
    if fn is None:
        fn = _ENTRIES.setdefault((dispatcher, sig), dispatcher.compile(sig))
    return fn


def interleaved(n, chunk):
    """An order of n runs in which chunk k holds runs k, k + K, k + 2K, ... (K chunks): every chunk
    spans the whole grid. Neighbouring grid points have runs of like length (tens of steps to
    millions), and a chunk's lanes wait for its longest run, so chunks of neighbours waited most
    where the runs are long; mixed chunks also take alike times, so the threads end together.
    Each run's result depends on its own index only."""
    K = -(-n // chunk)
    return np.concatenate([np.arange(k, n, K) for k in range(K)])


class Chunk:
    """call(a, b): a kernel on runs a..b-1. Plain data and module-level classes, so that a Dask
    worker process can receive them; the kernel is looked up (compiled or loaded once) where it runs."""

    def __setstate__(self, state):
        # Arrays arrive read-only from Dask; numba would compile the kernels again for read-only
        # array types, so the worker keeps writable copies (the same types as on threads).
        def own(v):
            return np.array(v) if isinstance(v, np.ndarray) and not v.flags.writeable else v
        state["pk"] = dataclasses.replace(state["pk"], **{k: own(v) for k, v in vars(state["pk"]).items()})
        self.__dict__.update({k: own(v) for k, v in state.items()})


# A Dask client the sweeps hand their chunks to (`use_dask`); None: this machine's threads.
DASK = {"client": None}


def use_dask(spec, stream=None):
    """Connect the sweeps to Dask: spec "local" or "local:N" starts a LocalCluster of N worker
    processes (default: one per core), anything else is a scheduler address (tcp://host:8786).
    Returns the client; prints the dashboard's address."""
    from distributed import Client, LocalCluster
    if spec == "local" or spec.startswith("local:"):
        n = int(spec.partition(":")[2] or (os.cpu_count() or 1))
        if n < 1:
            raise ValueError(f"--dask {spec}: at least one worker")
        client = Client(LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                     dashboard_address=":0", silence_logs=logging.WARNING))
    else:
        client = Client(spec)
    DASK["client"] = client
    print(f"dask: {len(client.scheduler_info()['workers'])} workers, dashboard {client.dashboard_link}",
          file=stream or sys.stderr, flush=True)
    return client


class Job:
    """n runs of call(a, b) (runs a..b-1) in chunks of `chunk`; key: every input of the runs, so
    that kept chunks (under chunk_dir) are found again by the same inputs only."""

    def __init__(self, call, n, key, chunk=25, label="runs", chunk_dir=None, order=None):
        self.call, self.n, self.key, self.chunk, self.label, self.chunk_dir = call, n, key, chunk, label, chunk_dir
        self.order = order  # call's run a is run order[a] of the results (None: the same)


def run_jobs(jobs, threads=None, progress=True, label=None):
    """Every job's chunks on one pool (this machine's threads, or Dask after use_dask), so that no
    job waits for the one before it to finish; a finished chunk is kept (atomically) under its
    job's chunk_dir, and a rerun with the same inputs resumes. Returns one dict of arrays per job;
    LAST_SWEEP["job_busy_s"] holds each job's seconds in kernel calls (summed over the workers)."""
    threads = threads or os.cpu_count() or 1
    results, todo = [], []
    total = sum(j.n for j in jobs)
    prog = Progress(total, label or (jobs[0].label if len(jobs) == 1 else f"{len(jobs)} batches")) \
        if progress else None
    for ji, job in enumerate(jobs):
        pieces = [(i, min(i + job.chunk, job.n)) for i in range(0, job.n, job.chunk)]
        tag = None
        if job.chunk_dir:
            # The chunk size and order are part of the key: a kept chunk holds exactly the runs of its index.
            layout = f"/chunk={job.chunk}" + ("" if job.order is None else "/interleaved")
            digest = hashlib.sha256(job.key + layout.encode()).hexdigest()[:16]
            tag = os.path.join(job.chunk_dir, f"{job.label.replace(' ', '_')}-{digest}")
            os.makedirs(tag, exist_ok=True)
        results.append([None] * len(pieces))
        for ci, (a, b) in enumerate(pieces):
            path = tag and os.path.join(tag, f"{ci:06d}.npz")
            if path and os.path.exists(path):
                with np.load(path) as z:
                    results[ji][ci] = {k: z[k] for k in z.files}
                if prog:
                    prog.resume(b - a)
            else:
                todo.append((ji, ci, a, b, path))
    busy = [0.0] * len(jobs)

    def keep(ji, ci, path, res, dt):
        if path:
            atomic_save(path, **res)
        results[ji][ci] = res
        busy[ji] += dt
        if prog:
            prog.add(len(res["status"]))

    t0 = time.perf_counter()
    client = DASK["client"]
    if client is not None and todo and all(isinstance(j.call, Chunk) for j in jobs):
        _on_dask(client, jobs, todo, keep)
        threads = None
    else:
        def work(item):
            ji, ci, a, b, path = item
            t = time.perf_counter()
            res = jobs[ji].call(a, b)
            return item, res, time.perf_counter() - t

        ex = ThreadPoolExecutor(max_workers=threads)
        futs = [ex.submit(work, it) for it in todo]
        try:
            for fut in as_completed(futs):
                (ji, ci, _, _, path), res, dt = fut.result()
                keep(ji, ci, path, res, dt)
        except BaseException:
            # Ctrl-C: the waiting chunks are dropped and the running ones not waited for (the
            # caller leaves; every kept chunk was written whole).
            ex.shutdown(wait=False, cancel_futures=True)
            raise
        ex.shutdown()
    LAST_SWEEP.update(threads=threads, elapsed_s=time.perf_counter() - t0,
                      busy_s=sum(busy) if threads else None, chunks=len(todo), job_busy_s=busy,
                      resumed_runs=total - sum(b - a for _, _, a, b, _ in todo))
    return [_in_order({k: np.concatenate([r[k] for r in res]) for k in res[0]}, job.order)
            for job, res in zip(jobs, results)]


def _in_order(arrays, order):
    if order is None:
        return arrays
    out = {}
    for k, v in arrays.items():
        out[k] = np.empty_like(v)
        out[k][order] = v
    return out


def close_dask():
    """Close the client (and a LocalCluster it started); the sweeps use threads again."""
    client, DASK["client"] = DASK["client"], None
    if client is not None:
        cluster = client.cluster
        client.close()
        if cluster is not None:
            cluster.close()


def _on_dask(client, jobs, todo, keep):
    """The chunks as Dask tasks; this process keeps each result as it arrives (atomically), so
    workers need no shared disk. A task of a worker that dies is rerun by Dask elsewhere; a result
    depends only on its runs, so where it ran changes nothing."""
    from distributed import as_completed as dask_completed
    # Every job's data on every worker before any task runs: a broadcast to a worker that dies
    # while it runs a task would wait for it forever.
    needed = sorted({item[0] for item in todo})
    remote = dict(zip(needed, client.scatter([jobs[ji].call for ji in needed], broadcast=True)))
    futs = {client.submit(_run_remote, remote[item[0]], item[2], item[3], pure=False): item for item in todo}
    try:
        for fut in dask_completed(list(futs)):
            ji, ci, _, _, path = futs[fut]
            res, dt = fut.result()
            keep(ji, ci, path, res, dt)
    except BaseException:
        client.cancel(list(futs))
        raise


def _run_remote(call, a, b):
    t = time.perf_counter()
    res = call(a, b)
    return res, time.perf_counter() - t


# The last sweep of this process: its threads, wall time, and the time its threads spent in
# kernel calls (busy_s / (threads * elapsed_s) is the threads' utilisation; make bench prints it).
LAST_SWEEP = {}
