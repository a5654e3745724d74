"""ecos (a C++ co-simulation engine, `ecospy` from PyPI) on a .ssp written by `vbi run --ssp`:
prints the seconds of `step_until(STOP)` (fastest of REPEAT runs), and the largest |bridge midspan
deflection| sampled every SAMPLE seconds in one more run, for checking that what is timed is the
same physics. Needs the tbb wheel's libtbb.so.12 on LD_LIBRARY_PATH.

Usage: python ecos_peer.py SYSTEM.ssp STOP STEP [REPEAT] [SAMPLE]
"""
import sys
import time

from ecospy import EcosSimulation

ssp, stop, step = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
repeat = int(sys.argv[4]) if len(sys.argv) > 4 else 3
sample = float(sys.argv[5]) if len(sys.argv) > 5 else 0.008

best = float("inf")
for _ in range(repeat):
    sim = EcosSimulation(ssp_path=ssp, step_size=step)
    sim.init()
    start = time.perf_counter()
    sim.step_until(stop)
    best = min(best, time.perf_counter() - start)
    sim.terminate()
    sim.free()

sim = EcosSimulation(ssp_path=ssp, step_size=step)
sim.init()
peak, t = 0.0, 0.0
while t < stop - 1e-12:
    t = min(stop, t + sample)
    sim.step_until(t)
    peak = max(peak, abs(sim.get_real("bridge::midspan.u")))
sim.terminate()
sim.free()
print(f"{best:.6f} {peak:.9e}")
