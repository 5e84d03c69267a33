"""Writes a Pinocchio model, as Pinocchio's own URDF parser builds it, to a small text file
that the header-only C++ harness (pinocchio_bench.cpp) rebuilds without the URDF library.

Usage: python dump_pinocchio_model.py ROBOT.urdf fixed|floating OUT.txt   (needs `pin`)
Lines: `joint <type> <parent> <axis xyz> <R row-major 9> <p 3> <mass> <com 3> <I 6: xx xy yy xz yz zz>`
for every joint after the universe, then `frame <name> <parent joint> <R 9> <p 3>` for "tool".
"""

import sys

import pinocchio as pin


def numbers(xs):
    return " ".join(repr(float(x)) for x in xs)


def main(urdf, root, out):
    model = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer()) if root == "floating" else pin.buildModelFromUrdf(urdf)
    lines = []
    for j in range(1, model.njoints):
        joint = model.joints[j]
        kind = joint.shortname()
        axis = [0.0, 0.0, 0.0]
        if kind == "JointModelRevoluteUnaligned":
            axis = list(joint.extract().axis)
        m = model.jointPlacements[j]
        inertia = model.inertias[j]
        i = inertia.inertia
        lines.append(
            f"joint {kind} {model.parents[j]} {numbers(axis)} {numbers(m.rotation.flatten())} {numbers(m.translation)} "
            f"{inertia.mass!r} {numbers(inertia.lever)} {numbers([i[0, 0], i[0, 1], i[1, 1], i[0, 2], i[1, 2], i[2, 2]])}"
        )
    f = model.frames[model.getFrameId("tool")]
    lines.append(f"frame tool {f.parentJoint} {numbers(f.placement.rotation.flatten())} {numbers(f.placement.translation)}")
    with open(out, "w") as fh:
        fh.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main(*sys.argv[1:4])
