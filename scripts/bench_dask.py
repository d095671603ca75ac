"""The Dask path's overhead (not a test): the same sweep on this machine's threads and on a
LocalCluster with one worker process per core, in one command, each after a warm-up that loads
the compiled kernels; prints both wall times, their ratio, and whether the tables are equal."""
import argparse
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from dual_learner import cli, sweep_file  # noqa: E402
from dual_learner.engine.jobs import close_dask, use_dask  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def timed(sw, out):
    t = time.perf_counter()
    sweep_file.run(sw, out)
    return time.perf_counter() - t


def table(out):
    import pyarrow.parquet as pq
    t = pq.read_table(os.path.join(out, "runs.parquet")).to_pydict()
    return {k: (np.asarray(v).view(np.uint64).tolist() if np.asarray(v).dtype == np.float64 else v)
            for k, v in t.items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("sweep", nargs="?", default=os.path.join(ROOT, "config", "sweeps", "bench_dask.yaml"))
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    args = ap.parse_args()
    sw = sweep_file.load(args.sweep, cli.preset_paths)
    warm = sweep_file.from_dict({"base": "paper", "learners": ["combined"], "inits": {"points": [[1.0, -1.0]]},
                                "runs": 1}, "<warm-up>", cli.preset_paths)
    with tempfile.TemporaryDirectory() as tmp:
        sweep_file.run(warm, os.path.join(tmp, "w0"))
        threads = timed(sw, os.path.join(tmp, "threads"))
        client = use_dask(f"local:{args.workers}")
        try:
            # Each worker loads the kernels once (from the cache the first sweep filled).
            client.run(lambda: sweep_file.run(warm, tempfile.mkdtemp()) and None)
            dask = timed(sw, os.path.join(tmp, "dask"))
        finally:
            close_dask()
        same = table(os.path.join(tmp, "threads")) == table(os.path.join(tmp, "dask"))
    print(f"threads ({os.cpu_count()})          : {threads:7.1f} s")
    print(f"LocalCluster ({args.workers} workers): {dask:7.1f} s   dask / threads = {dask / threads:.3f} "
          f"(target <= 1.10); tables equal: {same}")


if __name__ == "__main__":
    main()
