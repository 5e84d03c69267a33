"""Renders one frame of a run's 3D scene from its MCAP log to a PNG, with matplotlib.

What the Foxglove app's 3D panel draws (``assets/foxglove/orbhls.json``): the entities of
``/scene`` (the robots, the vehicle, the client structure) and ``/scene/wrenches`` (the
contact points and the wrench arrows), each at the pose of its frame in ``/tf``, all three
read with ``orbhls.log.read_log`` at the last message at or before ``--time``. The faces
of every primitive are drawn by depth in one collection (matplotlib has no depth buffer: a
face can still show through a larger one it should hide); meshes (``ModelPrimitive``) are
not loaded: their origin is marked and named.

    python scripts/render_scene.py run.mcap --time 3.0 --out docs/scene.png
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402
from orbhls.log import read_log  # noqa: E402

TOPICS = ("/tf", "/scene", "/scene/wrenches")
KINDS = ("arrows", "cubes", "spheres", "cylinders", "models")
_PRIMITIVE = re.compile(r"^(?P<entity>.+)\.(?P<kind>" + "|".join(KINDS) + r")\.(?P<j>\d+)\.")


def rotation(q):
    """The rotation matrix of a quaternion ``(x, y, z, w)``."""
    x, y, z, w = np.asarray(q, float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def pose(position, orientation):
    g = np.eye(4)
    g[:3, :3] = rotation(orientation)
    g[:3, 3] = position
    return g


def row(fields, t_ns):
    """The index of the last message at or before `t_ns`."""
    i = int(np.searchsorted(fields["log_time"], t_ns, side="right")) - 1
    if i < 0:
        raise SystemExit(f"no message at or before {t_ns * 1e-9} s")
    return i


def world_poses(tf, i):
    """{frame: 4x4 pose in `world`} of the /tf message `i`."""
    local = {}
    for name in tf:
        if name.endswith(".parent_frame_id"):
            frame = name[: -len(".parent_frame_id")]
            local[frame] = (
                str(tf[name][i]),
                pose(tf[f"{frame}.translation"][i], tf[f"{frame}.rotation"][i]),
            )
    out = {"world": np.eye(4)}

    def resolve(frame):
        if frame not in out:
            parent, g = local[frame]
            out[frame] = resolve(parent) @ g
        return out[frame]

    for frame in local:
        resolve(frame)
    return out


def primitives(fields, i):
    """{(entity, kind, j): {field: value}} of the scene message `i`, drawn ones only."""
    out = {}
    for name, column in fields.items():
        m = _PRIMITIVE.match(name)
        if m is None:
            continue
        key = (m["entity"], m["kind"], int(m["j"]))
        out.setdefault(key, {})[name[m.end() :]] = column[i]
    return {k: v for k, v in out.items() if not np.any(np.isnan(v["pose.position"]))}


def color(p):
    return tuple(np.asarray(p.get("color", [0.5, 0.5, 0.5, 1.0]), float))


def quads(grid):
    """The quadrilaterals of an (m, n, 3) grid of points."""
    return [
        np.array([grid[i, j], grid[i, j + 1], grid[i + 1, j + 1], grid[i + 1, j]])
        for i in range(grid.shape[0] - 1)
        for j in range(grid.shape[1] - 1)
    ]


def placed(g, pts):
    return pts @ g[:3, :3].T + g[:3, 3]


def cube(g, p):
    """Each face split in 8 x 8, so that the faces sort by depth with their neighbours."""
    half = np.asarray(p["size"], float) / 2.0
    s = np.linspace(-1.0, 1.0, 9)
    a, b = np.meshgrid(s, s, indexing="ij")
    one = np.ones_like(a)
    faces = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            uvw = [a, b]
            uvw.insert(axis, sign * one)
            faces += quads(placed(g, np.stack(uvw, axis=-1) * half))
    return faces


def revolved(g, radius, z, n=16):
    """The surface through the circles of `radius[i]` at heights `z[i]` about `z`."""
    u = np.linspace(0.0, 2.0 * np.pi, n + 1)
    r, zz = np.meshgrid(np.asarray(radius, float), u, indexing="ij")
    h = np.meshgrid(np.asarray(z, float), u, indexing="ij")[0]
    return quads(placed(g, np.stack([r * np.cos(zz), r * np.sin(zz), h], axis=-1)))


def sphere(g, p):
    r = np.asarray(p["size"], float) / 2.0
    v = np.linspace(0.0, np.pi, 7)
    scaled = g.copy()
    scaled[:3, :3] = g[:3, :3] @ np.diag(r)
    return revolved(scaled, np.sin(v), -np.cos(v), n=12)


def cylinder(g, p):
    d = np.asarray(p["size"], float)
    scaled = g.copy()
    scaled[:3, :3] = g[:3, :3] @ np.diag([d[0] / 2.0, d[1] / 2.0, d[2]])
    return revolved(scaled, [0.0, 1.0, 1.0, 0.0], [-0.5, -0.5, 0.5, 0.5])


def arrow(g, p):
    """A shaft and a cone along the `x` of its pose."""
    shaft, head = float(p["shaft_length"]), float(p["head_length"])
    rs, rh = float(p["shaft_diameter"]) / 2.0, float(p["head_diameter"]) / 2.0
    along_x = g.copy()
    along_x[:3, :3] = g[:3, :3] @ np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
    radius = [0.0, rs, rs, rh, 0.0]
    return revolved(along_x, radius, [0.0, 0.0, shaft, shaft, shaft + head], n=10)


# The legend's names of the entities (by id, else by the id's first part).
LABELS = {
    "hls": "HLS's orbital robot",
    "reference": "reference (ghost)",
    "facility": "facility arm",
    "vehicle": "vehicle",
    "client": "client structure",
    "facility/contact_point": "contact point",
    "reference/contact_point": "reference contact point",
    "facility/contact_force": "contact force",
    "facility/contact_moment": "contact moment",
    "facility/ft_force": "F/T force",
    "facility/ft_moment": "F/T moment",
    "reference/contact_force": "reference contact force",
    "reference/contact_moment": "reference contact moment",
}

SHAPES = {"cubes": cube, "spheres": sphere, "cylinders": cylinder, "arrows": arrow}


def render(log_path, t, out, elev=20.0, azim=-60.0, centre=None, half=None):
    """Draws the scene of `log_path` at `t` (s) into the PNG `out`, in the cube of half side
    `half` about `centre` (m; default: about everything); the number of primitives."""
    log = read_log(log_path, topics=TOPICS)
    missing = [topic for topic in TOPICS if topic not in log]
    if missing:
        raise SystemExit(f"{log_path}: no {', '.join(missing)}")
    t_ns = round(t * 1e9)
    frames = world_poses(log["/tf"], row(log["/tf"], t_ns))
    fig = plt.figure(figsize=(8, 7))
    ax = fig.add_subplot(projection="3d")
    # One collection of every face, so that they are drawn by depth (painter's algorithm).
    faces, colors, marks, legend = [], [], [], {}
    drawn = 0
    for topic in ("/scene", "/scene/wrenches"):
        fields = log[topic]
        i = row(fields, t_ns)
        for (entity, kind, _), p in sorted(primitives(fields, i).items()):
            frame = str(fields[f"{entity}.frame_id"][i])
            g = frames[frame] @ pose(p["pose.position"], p["pose.orientation"])
            drawn += 1
            if kind == "models":
                marks.append((g[:3, 3], Path(str(p["url"])).name))
                continue
            shape = SHAPES[kind](g, p)
            faces += shape
            colors += [color(p)] * len(shape)
            label = LABELS.get(entity, LABELS.get(entity.split("/")[0], entity))
            if kind == "cubes" and entity.endswith("/spacecraft"):
                label += ": spacecraft"
            legend.setdefault(label, color(p))
    points = np.concatenate(faces + [np.array([m[0] for m in marks]).reshape(-1, 3)])
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre = (lo + hi) / 2.0 if centre is None else np.asarray(centre, float)
    half = max(np.max(hi - lo) / 2.0, 0.1) * 1.05 if half is None else half
    # The faces in the view only (their centres in its cube).
    inside = [np.all(np.abs(f.mean(axis=0) - centre) <= half) for f in faces]
    ax.add_collection3d(
        Poly3DCollection(
            [f for f, keep in zip(faces, inside, strict=True) if keep],
            facecolors=[c for c, keep in zip(colors, inside, strict=True) if keep],
            edgecolors="none",
            linewidths=0,
        )
    )
    ax.legend(
        handles=[Patch(facecolor=c, label=label) for label, c in legend.items()],
        loc="upper left",
        fontsize=7,
    )
    for at, name in marks:
        ax.scatter(*at, marker="x", color="k")
        ax.text(*at, name, fontsize=6)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=elev, azim=azim)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(f"{Path(log_path).name} at t = {t:g} s")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return drawn


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("log", help="the MCAP log of a run")
    parser.add_argument("--time", type=float, default=0.0, help="simulated time (s)")
    parser.add_argument("--out", default="scene.png", help="the PNG to write")
    parser.add_argument("--elev", type=float, default=20.0, help="view elevation (deg)")
    parser.add_argument("--azim", type=float, default=-60.0, help="view azimuth (deg)")
    parser.add_argument("--centre", type=float, nargs=3, help="centre of the view (m)")
    parser.add_argument("--half", type=float, help="half side of the view (m)")
    a = parser.parse_args()
    n = render(a.log, a.time, a.out, a.elev, a.azim, a.centre, a.half)
    print(f"{a.out}: {n} primitives at t = {a.time} s")


if __name__ == "__main__":
    main()
