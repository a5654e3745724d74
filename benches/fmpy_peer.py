"""Peer of the master benchmark: the same Gauss-Seidel coupling (vehicle first, inputs held over the
step) of Vehicle.fmu and Bridge.fmu written with fmpy's FMU2Slave. Prints `<seconds> <midspan.u at end>`.

Usage: python fmpy_peer.py VEHICLE.fmu BRIDGE.fmu CONTACTS STEP END
"""
import sys
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def open_fmu(path, name):
    md = read_model_description(path)
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    slave.instantiate()
    return slave, {v.name: v.valueReference for v in md.modelVariables}


def main():
    vehicle_path, bridge_path, n, h, end = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
    vehicle, vv = open_fmu(vehicle_path, "vehicle")
    bridge, bv = open_fmu(bridge_path, "bridge")
    to_bridge = [(vv[f"contact[{i}].{k}"], bv[f"contact[{i}].{k}"]) for i in range(1, n + 1) for k in ("x", "force")]
    to_vehicle = [(bv[f"contact[{i}].{k}"], vv[f"contact[{i}].{k}"]) for i in range(1, n + 1) for k in ("u", "v", "a")]
    vb_out, vb_in = [a for a, _ in to_bridge], [b for _, b in to_bridge]
    bv_out, bv_in = [a for a, _ in to_vehicle], [b for _, b in to_vehicle]
    start = time.perf_counter()
    for s in (vehicle, bridge):
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
    bridge.setReal(vb_in, vehicle.getReal(vb_out))
    vehicle.setReal(bv_in, bridge.getReal(bv_out))
    for s in (vehicle, bridge):
        s.exitInitializationMode()
    steps = int(round(end / h))
    for k in range(steps):
        t = k * h
        vehicle.setReal(bv_in, bridge.getReal(bv_out))
        vehicle.doStep(t, h)
        bridge.setReal(vb_in, vehicle.getReal(vb_out))
        bridge.doStep(t, h)
    elapsed = time.perf_counter() - start
    print(f"{elapsed:.6f} {bridge.getReal([bv['midspan.u']])[0]:.12e}")


if __name__ == "__main__":
    main()
