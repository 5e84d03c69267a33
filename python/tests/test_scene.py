"""The log's 3D scene (``/scene``, ``/scene/wrenches``, ``foxglove.SceneUpdate``) read back:
every entity on a frame of ``/tf``, one entity per URDF link per robot, capsules where a
URDF has no geometry and its primitives where it has, the spacecraft as the box of its
inertia, the arrows equal to the wrenches of their own channels at the same times (scaled),
the reference as a translucent ghost on its own frames; the Foxglove layout's topics and
field paths are in a run's log; the render script draws a frame to a PNG."""

import json
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from conftest import ASSETS, scenario_copy
from orbhls.log import read_log

pytest.importorskip("mcap.reader", reason="reading the MCAP log needs the mcap package")
pytest.importorskip("mcap_protobuf.decoder", reason="decoding the log needs mcap-protobuf-support")

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ASSETS / "scenarios"
VISUALS = ASSETS / "tests" / "lwr4_visuals.urdf"
LAYOUT = ASSETS / "foxglove" / "orbhls.json"
# The stated scale of the arrows (crates/sim/src/log/scene/wrenches.rs): m per N, m per N m.
FORCE_SCALE = 0.01
MOMENT_SCALE = 0.1
# The F/T contact thresholds of the scenarios (sensors.ft_force_threshold, _torque_): below
# them no arrow is drawn.
THRESHOLDS = (0.6, 0.03)
SCENE = ("/scene", "/scene/wrenches")


# Scenario 1's first push moved to 0.1 s for 0.15 s, inside a 0.3 s run.
PUSH = (r"^start = 8\.0\nduration = 0\.5$", "start = 0.1\nduration = 0.15")


@pytest.fixture(scope="module")
def pushed(tmp_path_factory):
    """Scenario 1 (LWR-4), 0.3 s with a push, M1: its log read back."""
    d = tmp_path_factory.mktemp("scene")
    s = scenario_copy(d, SCENARIOS / "scenario1_lwr4.toml", 0.3, [PUSH])
    log = d / "run.mcap"
    s.run("m1", log=log, series=False)
    return log, read_log(log)


@pytest.fixture(scope="module")
def visuals(tmp_path_factory):
    """Scenario 1 with the facility arm of the visuals fixture, 0.05 s."""
    d = tmp_path_factory.mktemp("visuals")
    arm = (r'^arm_urdf = ".*"$', f'arm_urdf = "{VISUALS.as_posix()}"')
    s = scenario_copy(d, SCENARIOS / "scenario1_lwr4.toml", 0.05, [arm])
    log = d / "run.mcap"
    s.run("m1", log=log, series=False)
    return read_log(log, topics=["/tf", "/scene"])


@pytest.fixture(scope="module")
def vehicle(tmp_path_factory):
    """Scenario 1 on the admittance vehicle (a client plane), 0.05 s."""
    d = tmp_path_factory.mktemp("vehicle")
    s = scenario_copy(d, SCENARIOS / "scenario1_vehicle.toml", 0.05)
    log = d / "run.mcap"
    s.run("m3", log=log, series=False)
    return read_log(log, topics=["/tf", "/scene", "/scene/wrenches"])


def links(urdf):
    return [link.get("name") for link in ET.parse(urdf).getroot().iter("link")]


def entities(fields):
    """The entity ids of a scene channel."""
    return {name[: -len(".frame_id")] for name in fields if name.endswith(".frame_id")}


def frames(tf):
    return {name[: -len(".parent_frame_id")] for name in tf if name.endswith(".parent_frame_id")}


def primitives(fields, entity, kind):
    """{j: {field: column}} of one entity's primitives of `kind`."""
    out = {}
    prefix = f"{entity}.{kind}."
    for name, column in fields.items():
        if name.startswith(prefix):
            j, field = name[len(prefix) :].split(".", 1)
            out.setdefault(int(j), {})[field] = column
    return out


def rotation(q):
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def test_every_entity_is_frame_locked_on_a_frame_of_tf(pushed, vehicle):
    for log in (pushed[1], vehicle):
        in_tf = frames(log["/tf"]) | {"world"}
        for topic in SCENE:
            fields = log[topic]
            ids = entities(fields)
            assert ids, topic
            for e in ids:
                assert set(fields[f"{e}.frame_id"]) <= in_tf, (topic, e)
                assert fields[f"{e}.frame_locked"].all(), (topic, e)


def test_each_robot_has_one_entity_per_urdf_link_and_its_frames(pushed):
    _, log = pushed
    ids, in_tf = entities(log["/scene"]), frames(log["/tf"])
    for prefix, urdf in [
        ("hls", ASSETS / "orbital_lwr4.urdf"),
        ("reference", ASSETS / "orbital_lwr4.urdf"),
        ("facility", ASSETS / "lwr4.urdf"),
    ]:
        names = links(urdf)
        mine = {e for e in ids if e.startswith(prefix + "/")}
        assert mine == {f"{prefix}/{n}" for n in names}, prefix
        assert len(mine) == len(names)
        # Every link has its frame in /tf, the fixed ones (link_0, tool) included.
        assert {f"{prefix}/{n}" for n in names} <= in_tf, prefix
        for e in mine:
            assert set(log["/scene"][f"{e}.frame_id"]) == {e}
    # A fixed base and no client structure: nothing else.
    assert ids == {e for e in ids if e.split("/")[0] in ("hls", "reference", "facility")}


def test_links_without_geometry_are_capsules_between_their_frames(pushed):
    _, log = pushed
    scene = log["/scene"]
    joints = ET.parse(ASSETS / "lwr4.urdf").getroot().iter("joint")
    children = {}
    for j in joints:
        xyz = np.array([float(v) for v in j.find("origin").get("xyz").split()])
        children.setdefault(j.find("parent").get("link"), []).append(xyz)
    for link in links(ASSETS / "lwr4.urdf"):
        e = f"facility/{link}"
        assert not primitives(scene, e, "cubes") and not primitives(scene, e, "models")
        cylinders = primitives(scene, e, "cylinders")
        segments = [c for c in children.get(link, []) if np.linalg.norm(c) > 1e-9]
        assert len(cylinders) == len(segments), link
        for c, p in zip(segments, cylinders.values(), strict=True):
            # A cylinder from the frame's origin to the child's, along its z axis.
            np.testing.assert_allclose(p["size"][0][2], np.linalg.norm(c), rtol=1e-12)
            np.testing.assert_allclose(p["pose.position"][0], c / 2, atol=1e-12)
            axis = rotation(p["pose.orientation"][0])[:, 2]
            np.testing.assert_allclose(axis, c / np.linalg.norm(c), atol=1e-12)
        # A sphere at each end (one where the link has no child).
        assert len(primitives(scene, e, "spheres")) == max(1, 2 * len(segments)), link


def test_the_spacecraft_is_the_box_of_its_inertia(pushed):
    _, log = pushed
    root = ET.parse(ASSETS / "orbital_lwr4.urdf").getroot()
    sc = next(link for link in root.iter("link") if link.get("name") == "spacecraft")
    mass = float(sc.find("inertial/mass").get("value"))
    com = [float(v) for v in sc.find("inertial/origin").get("xyz").split()]
    i = sc.find("inertial/inertia")
    inertia = np.diag([float(i.get(k)) for k in ("ixx", "iyy", "izz")])
    for prefix in ("hls", "reference"):
        (box,) = primitives(log["/scene"], f"{prefix}/spacecraft", "cubes").values()
        a, b, c = box["size"][0]
        r = rotation(box["pose.orientation"][0])
        # The uniform box of that mass and those sides has the URDF's inertia.
        own = mass / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
        np.testing.assert_allclose(r @ own @ r.T, inertia, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(box["pose.position"][0], com, atol=1e-12)


def test_a_urdf_with_geometry_gives_its_primitives(visuals):
    scene = visuals["/scene"]
    prim = {
        link: {
            kind: primitives(scene, f"facility/{link}", kind)
            for kind in ("cubes", "cylinders", "spheres", "models")
        }
        for link in links(VISUALS)
    }
    (box,) = prim["link_1"]["cubes"].values()
    np.testing.assert_allclose(box["size"][0], [0.1, 0.12, 0.2])
    np.testing.assert_allclose(box["pose.position"][0], [0, 0, 0.1])
    np.testing.assert_allclose(box["color"][0], [0.5, 0.5, 0.5, 1.0], err_msg="named material")
    assert not any(prim["link_1"][k] for k in ("cylinders", "spheres", "models"))
    (cyl,) = prim["link_2"]["cylinders"].values()
    np.testing.assert_allclose(cyl["size"][0], [0.12, 0.12, 0.18])
    np.testing.assert_allclose(cyl["color"][0], [1.0, 0.5, 0.0, 1.0], err_msg="inline colour")
    assert not prim["link_2"]["spheres"], "a cylinder, not a capsule"
    (sph,) = prim["link_3"]["spheres"].values()
    np.testing.assert_allclose(sph["size"][0], [0.14, 0.14, 0.14])
    assert not prim["link_3"]["cylinders"]
    (mesh,) = prim["link_4"]["models"].values()
    want = (VISUALS.parent / "meshes" / "link_4.stl").resolve()
    assert mesh["url"][0] == f"file://{want}"
    np.testing.assert_allclose(mesh["scale"][0], [0.001] * 3)
    np.testing.assert_allclose(rotation(mesh["pose.orientation"][0])[:, 0], [0, 1, 0], atol=1e-12)
    # Collision geometry only: drawn, translucent.
    (col,) = prim["link_5"]["cubes"].values()
    np.testing.assert_allclose(col["size"][0], [0.08, 0.08, 0.2])
    assert col["color"][0][3] < 1.0
    # The links without geometry: capsules.
    for link in ("link_0", "link_6"):
        assert prim[link]["cylinders"] and prim[link]["spheres"], link
        assert not prim[link]["cubes"] and not prim[link]["models"], link
    # The same links: one entity each, on frames of /tf.
    ids = {e for e in entities(scene) if e.startswith("facility/")}
    assert ids == {f"facility/{n}" for n in links(VISUALS)}
    assert ids <= frames(visuals["/tf"])


def arrow_vectors(fields, entity, scale):
    """The vector of an entity's arrow per message (NaN where none is drawn)."""
    arrows = primitives(fields, entity, "arrows")
    if not arrows:
        return np.full((len(fields["log_time"]), 3), np.nan)
    (a,) = arrows.values()
    length = a["shaft_length"] + a["head_length"]
    out = []
    for q, n in zip(a["pose.orientation"], length, strict=True):
        out.append(np.full(3, np.nan) if np.isnan(n) else rotation(q)[:, 0] * n / scale)
    return np.array(out)


def test_the_arrows_are_the_wrenches_of_their_channels(pushed):
    _, log = pushed
    w = log["/scene/wrenches"]
    np.testing.assert_array_equal(w["log_time"], log["/tf"]["log_time"], "with every /tf")
    at = {t: i for i, t in enumerate(log["/contact"]["log_time"])}
    rows = [at[t] for t in w["log_time"]]
    contact, ft = log["/contact"], log["/measurement"]
    cases = [
        ("facility/contact_force", contact["facility.wrench"][rows, :3], FORCE_SCALE, 0),
        ("facility/contact_moment", contact["facility.wrench"][rows, 3:], MOMENT_SCALE, 1),
        ("facility/ft_force", ft["f_e"][rows, :3], FORCE_SCALE, 0),
        ("facility/ft_moment", ft["f_e"][rows, 3:], MOMENT_SCALE, 1),
        ("reference/contact_force", contact["reference.wrench"][rows, :3], FORCE_SCALE, 0),
        ("reference/contact_moment", contact["reference.wrench"][rows, 3:], MOMENT_SCALE, 1),
    ]
    for entity, want, scale, kind in cases:
        got = arrow_vectors(w, entity, scale)
        drawn = np.linalg.norm(want, axis=1) >= THRESHOLDS[kind]
        np.testing.assert_array_equal(~np.isnan(got[:, 0]), drawn, entity)
        np.testing.assert_allclose(got[drawn], want[drawn], rtol=1e-9, atol=1e-12, err_msg=entity)
        if kind == 0:
            assert drawn.sum() >= 5, f"{entity}: the push is drawn"
    # The contact point: red while the contact is active.
    active = contact["facility.active"][rows]
    (point,) = primitives(w, "facility/contact_point", "spheres").values()
    red = point["color"][:, 0] > 0.8
    np.testing.assert_array_equal(red, active)
    assert active.any() and not active.all()


def test_the_ghost_is_the_reference_robot_on_its_frames(pushed):
    _, log = pushed
    scene, tf = log["/scene"], log["/tf"]
    for e in entities(scene):
        alphas = [
            p["color"][0][3]
            for kind in ("cylinders", "spheres")
            for p in primitives(scene, e, kind).values()
        ]
        if e.startswith("reference/"):
            assert max(alphas) < 0.5, e
        else:
            assert min(alphas) == 1.0, e
    # The spacecraft's box: translucent on both, the ghost's more.
    (box,) = primitives(scene, "hls/spacecraft", "cubes").values()
    (ghost,) = primitives(scene, "reference/spacecraft", "cubes").values()
    assert ghost["color"][0][3] < box["color"][0][3] < 1.0
    # The ghost's frames are the reference's: its spacecraft at the reference's pose.
    at = {t: i for i, t in enumerate(log["/reference_state"]["log_time"])}
    rows = [at[t] for t in tf["log_time"]]
    np.testing.assert_array_equal(
        tf["reference/spacecraft.translation"], log["/reference_state"]["g_b.position"][rows]
    )
    assert set(tf["reference/spacecraft.parent_frame_id"]) == {"world"}


def test_a_vehicle_facility_has_its_vehicle_and_client(vehicle):
    scene = vehicle["/scene"]
    assert set(scene["vehicle.frame_id"]) == {"facility/link_0"}
    (disc,) = primitives(scene, "vehicle", "cylinders").values()
    np.testing.assert_allclose(disc["size"][0], [0.25, 0.25, 0.05])
    assert set(scene["client.frame_id"]) == {"world"}
    (plate,) = primitives(scene, "client", "cubes").values()
    # The plane of scenario1_vehicle.toml: point (0.646, 0, 0), normal -x; the plate's face on
    # it, centred on the projection of the spacecraft's initial position (0, 0, 1.2).
    normal = rotation(plate["pose.orientation"][0])[:, 2]
    np.testing.assert_allclose(normal, [-1, 0, 0], atol=1e-12)
    face = plate["pose.position"][0] + normal * plate["size"][0][2] / 2
    np.testing.assert_allclose(face, [0.646, 0, 1.2], atol=1e-12)
    hls = {e for e in entities(scene) if e.startswith("hls/")}
    assert len(hls) == len(links(ASSETS / "orbital_lwr4_600kg.urdf"))


def layout_paths(layout):
    """The topics of the 3D panel and the message paths of the Plot panels."""
    topics, paths = set(), []
    for panel, config in layout["configById"].items():
        if panel.startswith("3D!"):
            topics |= set(config["topics"])
        if panel.startswith("Plot!"):
            paths += [p["value"] for p in config["paths"]]
        if panel.startswith("Log!"):
            topics.add(config["topicToRender"])
    return topics, paths


def test_the_layout_references_topics_and_fields_of_a_run(tmp_path):
    layout = json.loads(LAYOUT.read_text())
    assert layout["layout"]["first"] in layout["configById"]
    topics, paths = layout_paths(layout)
    assert any(p.startswith("/orbital_state.momentum_map") for p in paths)
    assert any(p.startswith("/orbital_state.v_b") for p in paths)
    assert any(p.startswith("/contact.facility.wrench") for p in paths)
    assert any(p.startswith("/safety/state.") for p in paths)
    # A run that faults has every channel (the faults' ones from the fault on).
    fault = '\n[[fault]]\nkind = "nan_measurement"\nt = 0.03\njoint = 4\n'
    s = scenario_copy(tmp_path, SCENARIOS / "scenario1_lwr4.toml", 0.05, extra=fault)
    log = tmp_path / "run.mcap"
    r = s.run("m1", log=log, series=False)
    assert r["summary"]["faults"], "the run faulted"
    got = read_log(log)
    assert topics <= set(got)
    for path in paths:
        topic = max((t for t in got if path.startswith(t + ".")), key=len, default=None)
        assert topic is not None, path
        m = re.fullmatch(r"(?P<field>[\w.]+?)(\[(?P<i>\d+)\])?", path[len(topic) + 1 :])
        assert m is not None, path
        assert m["field"] in got[topic], path
        column = np.asarray(got[topic][m["field"]])
        if m["i"] is not None:
            assert column.ndim == 2 and int(m["i"]) < column.shape[1], path
        else:
            assert column.ndim == 1, path


def test_the_render_script_draws_a_frame(pushed, tmp_path):
    log, got = pushed
    out = tmp_path / "scene.png"
    script = ROOT / "scripts" / "render_scene.py"
    done = subprocess.run(
        [sys.executable, str(script), str(log), "--time", "0.2", "--out", str(out)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    n = int(re.search(r"(\d+) primitives", done.stdout).group(1))
    # Every primitive of the last messages at 0.2 s: the geometry and the arrows drawn.
    want = 0
    for topic in SCENE:
        fields = got[topic]
        i = np.searchsorted(fields["log_time"], 200_000_000, side="right") - 1
        for e in entities(fields):
            for kind in ("arrows", "cubes", "cylinders", "spheres", "models"):
                for p in primitives(fields, e, kind).values():
                    want += not np.isnan(p["pose.position"][i][0])
    assert n == want
    assert primitives(got["/scene/wrenches"], "facility/contact_force", "arrows")
