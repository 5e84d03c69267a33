"""What a full validation run must find: the status of every claim of the paper, and a band
around each headline figure. ``check`` lists every departure; the command fails on any, so a
change that turns a claim from reproduced into partly or not reproduced, or that moves a
headline figure out of its band, cannot be committed with a regenerated report unnoticed.

The statuses are the ones the report gives today, with the reasons it states (the claims that
are partly or not reproduced say why in their row). Unless a note says otherwise, a band is a
factor of two around today's figure: wide enough for a change of integrator or rounding,
narrow enough that a method losing its property, or a baseline gaining one, leaves it."""

from __future__ import annotations

from dataclasses import dataclass

from .claims import NOT_REPRODUCED, PARTLY, REPRODUCED, Claim

EXPECTED_STATUS: dict[str, str] = {
    "m1_momentum": REPRODUCED,
    "p1_momentum": REPRODUCED,
    "p1_twist": PARTLY,
    "contact_spikes": REPRODUCED,
    "p0_drift": REPRODUCED,
    "m3_momentum": PARTLY,
    "p1_contact": NOT_REPRODUCED,
    "scenario2": REPRODUCED,
    "theorem1": REPRODUCED,
    "theorem2": PARTLY,
    "m2_limit": REPRODUCED,
    "delays": REPRODUCED,
    "open_problem": REPRODUCED,
    "p1_filter": REPRODUCED,
}


@dataclass(frozen=True)
class Band:
    key: str
    """The claim."""
    path: tuple
    """Where the figure is in the claim's measured values (keys and indices)."""
    low: float
    high: float
    note: str = "a factor of two around today's value"


BANDS: tuple[Band, ...] = (
    Band("m1_momentum", ("drift", "linear"), 0.0, 1e-12, "M1 conserves 𝒥 to the last bit"),
    Band("m1_momentum", ("drift", "angular"), 0.0, 1e-12, "M1 conserves 𝒥 to the last bit"),
    Band("p1_momentum", ("drift", "linear"), 0.0099, 0.04),
    Band("contact_spikes", ("impact", "p1"), 0.115, 0.46),
    Band("contact_spikes", ("impact", "m1"), 0.039, 0.16),
    Band("p0_drift", ("default", "track", "base_position_max"), 0.1, 0.41),
    Band("p0_drift", ("m1_position",), 2.7e-5, 1.1e-4),
    Band("m3_momentum", ("hls_m3",), 0.0, 1e-12, "M3 conserves 𝒥 to the last bit"),
    Band("m3_momentum", ("hls_p1",), 0.0066, 0.027),
    Band("p1_contact", ("gain_linear",), 0.95, 1.1, "P1 and M3 gain the same momentum"),
    Band("scenario2", ("count",), 3, 10),
    Band("scenario2", ("balance",), 0.0, 0.16),
    Band("theorem1", ("known", 0), 4e-4, 1.6e-3),
    Band("theorem2", ("paper", "base_rotation_max"), 0.11, 0.45),
    Band("theorem2", ("general", "base_rotation_max"), 0.035, 0.14),
    Band("theorem2", ("body105", "base_rotation_max"), 0.0, 1.9e-3),
    Band("m2_limit", ("nominal", "base_position_max"), 0.0075, 0.031),
    Band("p1_filter", ("drift", 0), 0.026, 0.1),
    Band("p1_filter", ("drift", -1), 0.0097, 0.039),
)


def _at(values, path: tuple):
    for p in path:
        values = values[p]
    return values


def check(claims: tuple[Claim, ...], measured: dict[str, dict]) -> list[str]:
    """Every departure of ``measured`` from the expected statuses and bands, in words."""
    problems = []
    by_key = {c.key: c for c in claims}
    for key, want in EXPECTED_STATUS.items():
        if key not in measured:
            problems.append(f"{key}: not measured")
            continue
        got = by_key[key].verdict(measured[key])
        if got != want:
            problems.append(f"{key}: {got}, expected {want}")
    for b in BANDS:
        if b.key not in measured:
            continue
        try:
            x = float(_at(measured[b.key], b.path))
        except (KeyError, IndexError, TypeError) as e:
            problems.append(f"{b.key} {'.'.join(map(str, b.path))}: missing ({e!r})")
            continue
        if not b.low <= x <= b.high:
            where = ".".join(map(str, b.path))
            problems.append(f"{b.key} {where} = {x:g}, outside [{b.low:g}, {b.high:g}] ({b.note})")
    return problems
