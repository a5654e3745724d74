#!/usr/bin/env python3
"""The modes of an OpenSeesPy model along a track line, written as a vbi modes file (JSON).

    scripts/opensees-modes.py FRAME.toml OUT.json [--count N]

builds a vbi plane frame file (TOML) in OpenSeesPy — elasticBeamColumn elements with their
consistent mass (-cMass), lumped masses, the supports — solves its lowest N modes (ops.eigen), and
writes each mode's vertical displacement and rotation at the track's nodes, mass-normalised as
OpenSees's eigen returns them, in the modes-file format (DESIGN.md, "Any
bridge"). As a module: build(frame) and modes_file(frame, count) for one's own OpenSeesPy models.

OpenSeesPy's Linux wheel bundles BLAS and LAPACK in openseespylinux/lib: put that folder on
LD_LIBRARY_PATH.
"""
import argparse
import json
import math
import sys
import tomllib

import openseespy.opensees as ops


def section_values(section):
    """E, A, I and mass per length of a frame file's plane section (values, or a solid rectangle)."""
    shape = section.get("shape")
    if shape is None:
        area, inertia = section["A"], section.get("I", 0.0)
    elif shape["kind"] == "rectangle":
        area, inertia = shape["b"] * shape["h"], shape["b"] * shape["h"] ** 3 / 12.0
    else:
        raise SystemExit(f"shape {shape['kind']}: give its A and I for OpenSees")
    mass = section.get("mass_per_length")
    if mass is None:
        mass = section["density"] * area * section.get("mass_factor", 1.0)
    return section["E"], area, inertia, mass


def build(frame):
    """The frame file's plane frame as the current OpenSeesPy model; node k has tag k + 1."""
    if frame["kind"] != "plane":
        raise SystemExit("this script builds plane frames")
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    for k, (x, y) in enumerate(frame["nodes"]):
        ops.node(k + 1, x, y)
    names = {"u": 1, "v": 2, "rz": 3}
    for s in frame["supports"]:
        flags = [0, 0, 0]
        for d in s["fixed"]:
            flags[names[d] - 1] = 1
        ops.fix(s["node"] + 1, *flags)
    for m in frame.get("masses", []):
        ops.mass(m["node"] + 1, m["mass"], m["mass"], 0.0)
    ops.geomTransf("Linear", 1)
    tag = 0
    for group in frame["members"]:
        e, area, inertia, mass = section_values(frame["sections"][group["section"]])
        chain = group.get("chain", [])
        pairs = [(a, b) for a, b in zip(chain, chain[1:])] + [tuple(p) for p in group.get("pairs", [])]
        for a, b in pairs:
            tag += 1
            if group.get("link", False):
                ops.uniaxialMaterial("Elastic", tag, e)
                ops.element("truss", tag, a + 1, b + 1, area, tag, "-rho", mass, "-cMass")
            else:
                ops.element("elasticBeamColumn", tag, a + 1, b + 1, area, e, inertia, 1, "-mass", mass, "-cMass")


def modes(frame, count):
    """The lowest `count` modes: frequencies (Hz) and, per mode, its vertical displacement and
    rotation at the track's nodes, as OpenSees's eigen returns them: mass-normalised."""
    build(frame)
    lambdas = ops.eigen("-fullGenLapack", count)
    track = frame["track"]
    out = []
    for mode, lam in enumerate(lambdas, start=1):
        shape = [ops.nodeEigenvector(k + 1, mode, 2) for k in track]
        slope = [ops.nodeEigenvector(k + 1, mode, 3) for k in track]
        out.append((math.sqrt(lam) / (2 * math.pi), shape, slope))
    return out


def modes_file(frame, count, description="OpenSeesPy"):
    """The modes file (a dict) of the frame's lowest `count` modes along its track."""
    x0 = frame["nodes"][frame["track"][0]][0]
    stations = [frame["nodes"][k][0] - x0 for k in frame["track"]]
    stations[0] = 0.0
    return {
        "description": description,
        "length": stations[-1],
        "stations": stations,
        "modes": [{"frequency_hz": f, "shape": s, "slope": d} for f, s, d in modes(frame, count)],
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("frame", help="a vbi plane frame file (TOML)")
    parser.add_argument("out", help="the modes file to write (JSON)")
    parser.add_argument("--count", type=int, default=20)
    a = parser.parse_args()
    if a.out == a.frame:
        sys.exit("the output would overwrite the frame file")
    with open(a.frame, "rb") as f:
        frame = tomllib.load(f)
    data = modes_file(frame, a.count, f"the lowest {a.count} modes of {a.frame} by OpenSeesPy")
    with open(a.out, "w") as f:
        json.dump(data, f)
    print(f"{len(data['modes'])} modes, {data['modes'][0]['frequency_hz']:.4f} to {data['modes'][-1]['frequency_hz']:.4f} Hz, written to {a.out}")


if __name__ == "__main__":
    main()
