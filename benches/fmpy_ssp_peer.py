"""fmpy's simulate_ssp on a .ssp written by `vbi run --ssp`: prints the seconds it takes and the
largest |bridge midspan deflection| of its result (for checking that what is timed is the physics).

Usage: python fmpy_ssp_peer.py SYSTEM.ssp STOP STEP
"""
import sys
import time

import numpy as np
from fmpy.ssp.simulation import simulate_ssp

start = time.perf_counter()
result = simulate_ssp(sys.argv[1], stop_time=float(sys.argv[2]), step_size=float(sys.argv[3]))
elapsed = time.perf_counter() - start
print(f"{elapsed:.6f} {np.max(np.abs(result['bridge.midspan.u'])):.9e}")
