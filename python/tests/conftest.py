"""Shared fixtures: the LWR-4 models shipped in assets/ and small SE(3) helpers."""

import re
from pathlib import Path

import numpy as np
import orbhls
import pytest

ASSETS = Path(__file__).resolve().parents[2] / "assets"
LWR4 = ASSETS / "lwr4.urdf"
ORBITAL_LWR4 = ASSETS / "orbital_lwr4.urdf"
ORBITAL_LWR4_600KG = ASSETS / "orbital_lwr4_600kg.urdf"
TOOL = "tool"

# The channels of the MCAP log every run has (crates/sim/src/log.rs, TOPICS) and their
# schemas; M1 and M3 add LOG_PASSIVITY.
LOG_TOPICS = {
    "/orbital_state": "orbhls.OrbitalState",
    "/reference_state": "orbhls.OrbitalState",
    "/obsw_command": "orbhls.ObswCommand",
    "/facility_command": "orbhls.FacilityCommand",
    "/measurement": "orbhls.Measurement",
    "/contact": "orbhls.Contact",
    "/plant_state": "orbhls.PlantState",
    "/tf": "foxglove.FrameTransforms",
    "/contact/power": "orbhls.ContactPower",
    "/scene": "foxglove.SceneUpdate",
    "/scene/wrenches": "foxglove.SceneUpdate",
    "/safety/state": "orbhls.SafetyState",
}
LOG_PASSIVITY = {"/hls/passivity": "orbhls.Passivity"}
# The channels not written every period at 1 kHz: every how many periods.
LOG_EVERY = {"/tf": 10, "/scene/wrenches": 10, "/safety/state": 10, "/scene": 1000}


def log_counts(topics, k):
    """The messages per channel of a log of `k` periods at 1 kHz: `/tf`,
    `/scene/wrenches` and `/safety/state` every 10 ms (every tenth period), `/scene` every second, every other
    channel every period."""
    return {topic: len(range(0, k, LOG_EVERY.get(topic, 1))) for topic in topics}


def log_stamps(topic, stamps):
    """The time stamps of `topic`'s messages among those of every period, `stamps`."""
    return stamps[:: LOG_EVERY.get(topic, 1)]


@pytest.fixture(scope="session")
def fixed():
    """Fixed-base KUKA LWR-4 (the facility arm), gravity (0, 0, -9.81)."""
    return orbhls.Model.from_urdf(LWR4)


@pytest.fixture(scope="session")
def floating():
    """The orbital robot: a 105 kg spacecraft carrying the LWR-4, floating base."""
    return orbhls.Model.from_urdf(ORBITAL_LWR4, floating_base=True)


@pytest.fixture(scope="session")
def free():
    """The orbital robot in free fall (no gravity), as the HLS simulates it."""
    return orbhls.Model.from_urdf(ORBITAL_LWR4, floating_base=True, gravity=(0.0, 0.0, 0.0))


@pytest.fixture(scope="session")
def vehicle():
    """A vehicle-manipulator: the LWR-4 on a 600 kg floating vehicle."""
    return orbhls.Model.from_urdf(ORBITAL_LWR4_600KG, floating_base=True)


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)


def random_q(rng, model, scale=0.9):
    return rng.uniform(scale * model.lower, scale * model.upper)


def hat(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def exp_se3(twist):
    """exp of a twist [v; w] (linear first) as a 4x4 matrix."""
    v, w = np.asarray(twist[:3], float), np.asarray(twist[3:], float)
    th = np.linalg.norm(w)
    k = hat(w)
    if th < 1e-9:
        a, b, c = 1.0 - th**2 / 6.0, 0.5 - th**2 / 24.0, 1.0 / 6.0 - th**2 / 120.0
    else:
        a, b, c = np.sin(th) / th, (1.0 - np.cos(th)) / th**2, (th - np.sin(th)) / th**3
    g = np.eye(4)
    g[:3, :3] = np.eye(3) + a * k + b * k @ k
    g[:3, 3] = (np.eye(3) + b * k + c * k @ k) @ v
    return g


def random_pose(rng):
    g = exp_se3(np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-np.pi, np.pi, 3) / np.sqrt(3)]))
    return g


def wrench_to_inertial(g, p):
    """Ad_g^{-T} p: a body wrench [f; n] at the frame g, expressed at the origin, inertial axes."""
    r, t = g[:3, :3], g[:3, 3]
    f = r @ p[:3]
    return np.concatenate([f, r @ p[3:] + np.cross(t, f)])


def rel_close(ours, ref, what, rtol=1e-9):
    """Asserts ``max |ours - ref| <= rtol * max |ref|`` (and equal shapes), naming ``what``."""
    ours, ref = np.asarray(ours, float), np.asarray(ref, float)
    assert ours.shape == ref.shape, f"{what}: shape {ours.shape} vs {ref.shape}"
    err = np.max(np.abs(ours - ref))
    scale = max(np.max(np.abs(ref)), 1e-300)
    assert err <= rtol * scale, f"{what}: relative error {err / scale:.3e} > {rtol:.0e}"


def symmetrized(upper):
    """The symmetric matrix whose upper triangle is ``upper``'s (Pinocchio's CRBA fills only
    the upper one)."""
    return np.triu(upper) + np.triu(upper, 1).T


def scenario_copy(directory, source, duration, subs=(), extra=""):
    """A copy of `source` in `directory`, its model paths absolute, `duration` s long, with
    the regex substitutions `subs` and `extra` appended."""
    text = source.read_text()

    def absolute(m):
        return f'{m.group(1)} = "{(source.parent / m.group(2)).resolve().as_posix()}"'

    text = re.sub(r'^(urdf|arm_urdf) = "([^"]*)"', absolute, text, flags=re.M)
    text, k = re.subn(r"^duration = [0-9.]+$", f"duration = {duration}", text, count=1, flags=re.M)
    assert k == 1
    for pattern, repl in subs:
        text, k = re.subn(pattern, repl, text, count=1, flags=re.M)
        assert k == 1, pattern
    path = Path(directory) / source.name
    path.write_text(text + extra)
    return orbhls.Scenario.from_toml(path)
