"""OpenSees's own moving-load time history of a vbi plane frame file: a constant force crossing its
track at constant speed, spread on the two nodes of the element it is on (in proportion to the
distance), Newmark's average acceleration (γ = 1/2, β = 1/4), no damping. Prints JSON: the times
and the vertical displacement of the track nodes asked for.

    python opensees_passage.py FRAME.toml FORCE SPEED STEP NODE [NODE ...]
"""
import importlib.util
import json
import pathlib
import sys
import tomllib

import openseespy.opensees as ops

here = pathlib.Path(__file__).resolve().parent
spec = importlib.util.spec_from_file_location("om", here.parent.parent / "scripts" / "opensees-modes.py")
om = importlib.util.module_from_spec(spec)
spec.loader.exec_module(om)


def passage(frame, force, speed, step, nodes):
    om.build(frame)
    track = frame["track"]
    xs = [frame["nodes"][k][0] - frame["nodes"][track[0]][0] for k in track]
    ops.timeSeries("Constant", 1)
    ops.system("BandGeneral")
    ops.numberer("RCM")
    ops.constraints("Plain")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.algorithm("Linear")
    ops.analysis("Transient")
    steps = int(round(xs[-1] / speed / step))
    times, out = [0.0], [[0.0] * len(nodes)]
    for i in range(1, steps + 1):
        t = i * step
        x = speed * t
        ops.remove("loadPattern", 1)
        ops.pattern("Plain", 1, 1)
        if 0.0 < x < xs[-1]:
            e = max(j for j in range(len(xs) - 1) if xs[j] <= x)
            s = (x - xs[e]) / (xs[e + 1] - xs[e])
            ops.load(track[e] + 1, 0.0, -force * (1.0 - s), 0.0)
            ops.load(track[e + 1] + 1, 0.0, -force * s, 0.0)
        if ops.analyze(1, step) != 0:
            raise SystemExit(f"OpenSees failed at t = {t}")
        times.append(t)
        out.append([ops.nodeDisp(k + 1, 2) for k in nodes])
    return times, out


if __name__ == "__main__":
    frame_path, force, speed, step, *nodes = sys.argv[1:]
    with open(frame_path, "rb") as f:
        frame = tomllib.load(f)
    t, u = passage(frame, float(force), float(speed), float(step), [int(n) for n in nodes])
    print(json.dumps({"time": t, "u": u}))
