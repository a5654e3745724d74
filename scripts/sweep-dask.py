#!/usr/bin/env python3
"""Runs the shards of a `vbi sweep` as processes on a Dask cluster, then merges them.

Each shard is one `vbi sweep SCENARIO --<parameter> RANGE --shard K/N --out DIR` process on a Dask
worker (a local cluster of processes by default, or the scheduler at --scheduler); every shard writes
its own case files into DIR, a shared folder, so a failed shard is simply submitted again (the cases it
wrote are skipped; the script retries a failed shard twice). `vbi sweep merge DIR` then joins them.

The shards are many and small (by default eight per worker thread, at most one per case), so that the scheduler balances
the work as workers finish: a slow case holds up only its shard. Each shard's process is held to the
threads of the worker that runs it (RAYON_NUM_THREADS, which also bounds the modal analysis's pool),
so a node's workers do not each take all its cores.

Usage: scripts/sweep-dask.py [--vbi VBI] [--scheduler ADDRESS] [--workers W] SCENARIO PARAMETER RANGE DIR [SHARDS]
  PARAMETER is speeds, primary-damping, secondary-damping, damping or seeds (vbi sweep's option
  without --), e.g. scripts/sweep-dask.py scenarios/virm6-coach-25m.toml speeds 50:300:1 study
"""
import argparse
import os
import subprocess
import sys

from dask.distributed import Client, LocalCluster


def shard(vbi, scenario, option, values, out, k, n):
    """One shard as a process held to its worker's threads; its error output becomes the task's error."""
    from dask.distributed import get_worker

    command = [vbi, "sweep", scenario, f"--{option}", values, "--shard", f"{k}/{n}", "--out", out, "--quiet"]
    threads = max(1, int(get_worker().state.nthreads))
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    result = subprocess.run(command, capture_output=True, text=True, env=env)
    if result.returncode != 0:
        raise RuntimeError(f"shard {k}/{n}: {result.stderr.strip()}")
    return k


def cases(values):
    """The number of cases of A:B:STEP or A:B (seeds), at least 1 (vbi checks the range itself)."""
    try:
        parts = [float(v) for v in values.split(":")]
        if len(parts) == 2:
            return max(1, int(parts[1] - parts[0]) + 1)
        return max(1, int((parts[1] - parts[0]) / parts[2] * (1 + 1e-12)) + 1)
    except (ValueError, ZeroDivisionError, IndexError):
        return 1


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--vbi", default="target/release/vbi")
    p.add_argument("--scheduler", help="address of a running Dask scheduler (default: a local cluster)")
    p.add_argument("--workers", type=int, default=2, help="processes of the local cluster")
    p.add_argument("scenario")
    p.add_argument("option", choices=["speeds", "primary-damping", "secondary-damping", "damping", "seeds"])
    p.add_argument("values", help="A:B:STEP, or A:B for seeds")
    p.add_argument("out")
    p.add_argument("shards", type=int, nargs="?", help="default: eight per worker thread")
    a = p.parse_args()
    if a.shards is not None and a.shards < 1:
        sys.exit("shards must be at least 1")
    # Workers may start elsewhere: every path absolute (DIR on a folder all workers share).
    a.vbi, a.scenario, a.out = (os.path.abspath(p) for p in (a.vbi, a.scenario, a.out))
    if a.scheduler:
        client = Client(a.scheduler)
    else:
        client = Client(LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True, dashboard_address=None))
    with client:
        if a.shards is None:
            threads = sum(w["nthreads"] for w in client.scheduler_info()["workers"].values())
            a.shards = min(8 * max(1, threads), cases(a.values))
        futures = client.map(shard, *zip(*[(a.vbi, a.scenario, a.option, a.values, a.out, k, a.shards)
                                          for k in range(1, a.shards + 1)]), pure=False, retries=2)
        done = client.gather(futures)
        print(f"{len(done)} shards done on {len(client.scheduler_info()['workers'])} Dask workers")
    merged = subprocess.run([a.vbi, "sweep", "merge", a.out])
    sys.exit(merged.returncode)


if __name__ == "__main__":
    main()
