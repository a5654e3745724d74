"""Peer of the 3D arch benchmark: SciPy's eigsh (ARPACK, shift-invert about sigma) on the same K and M.
Reads DIR/{k,m}_{rows,cols,vals}.bin (little-endian u64, u64, f64), prints JSON with the seconds and
the frequencies in Hz.

Usage: python eigsh_peer.py DIR N SIGMA
"""
import json
import sys
import time

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.linalg import eigsh


def load(directory, name, n):
    rows = np.fromfile(f"{directory}/{name}_rows.bin", dtype="<u8")
    cols = np.fromfile(f"{directory}/{name}_cols.bin", dtype="<u8")
    vals = np.fromfile(f"{directory}/{name}_vals.bin", dtype="<f8")
    return coo_matrix((vals, (rows, cols)), shape=(n, n)).tocsc()


def main():
    directory, count, sigma = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
    n = int(open(f"{directory}/n.txt").read())
    k, m = load(directory, "k", n), load(directory, "m", n)
    start = time.perf_counter()
    values = eigsh(k, k=count, M=m, sigma=sigma, which="LM", return_eigenvectors=False)
    seconds = time.perf_counter() - start
    hz = np.sqrt(np.maximum(np.sort(values), 0.0)) / (2 * np.pi)
    print(json.dumps({"seconds": seconds, "frequencies_hz": hz.tolist()}))


if __name__ == "__main__":
    main()
