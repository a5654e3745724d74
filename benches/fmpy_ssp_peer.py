"""fmpy's simulate_ssp on a .ssp written by `vbi run --ssp`: prints the seconds it takes.

Usage: python fmpy_ssp_peer.py SYSTEM.ssp STOP STEP
"""
import sys
import time

from fmpy.ssp.simulation import simulate_ssp

start = time.perf_counter()
simulate_ssp(sys.argv[1], stop_time=float(sys.argv[2]), step_size=float(sys.argv[3]))
print(f"{time.perf_counter() - start:.6f}")
