"""The report writer: numbers as text, markdown tables, and ``validation.md``."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from .runs import Result

if TYPE_CHECKING:
    from .claims import Claim


def fmt(x, digits=3) -> str:
    """A number with ``digits`` significant digits (exponent form below 1e-3 and from 1e4)."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    if x == 0:
        return "0"
    if abs(x) >= 1e4 or abs(x) < 1e-3:
        return f"{x:.{digits - 1}e}"
    return f"{x:.{digits}g}"


def cell(s) -> str:
    """A markdown table cell: pipes escaped."""
    return str(s).replace("|", "\\|")


def table(header: list[str], rows: list[list[str]]) -> str:
    """A markdown table; the cells are used as given."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


@dataclass
class Section:
    """What an experiment adds to the report: markdown text and the measured values of its
    claims, by claim key."""

    text: str
    measured: dict[str, dict] = field(default_factory=dict)


def claims_table(claims: tuple[Claim, ...], measured: dict[str, dict]) -> str:
    """The rows of the claims whose values were measured, in the order of ``claims``."""
    rows = []
    for c in claims:
        m = measured.get(c.key)
        if m is None:
            continue
        rows.append(
            f"| {cell(c.claim)} | {cell(c.ref)} | {cell(c.paper)} | {cell(c.measured(m))} "
            f"| **{c.verdict(m)}** | {cell(c.why)} |"
        )
    return "\n".join(rows)


def write(
    claims: tuple[Claim, ...], sections: list[Section], results: dict[str, Result], quick: bool
) -> str:
    """The text of ``validation.md``: the claims table, the sections, the runs that stopped."""
    measured: dict[str, dict] = {}
    for s in sections:
        measured.update(s.measured)
    stopped = [r for r in results.values() if not r.ok]
    stopped_txt = (
        "\n".join(f"- `{r.run.tag}` ({r.run.method.upper()}): {r.error}" for r in stopped)
        or "- none"
    )
    mode = "quick (shortened runs and sweeps)" if quick else "full"
    body = "\n".join(s.text.strip("\n") + "\n" for s in sections)
    return f"""# Validation of orbhls against the paper's experiments

Evidence for Mishra et al., "Inertia-decoupled equations for hardware-in-the-loop simulation of
an orbital robot with external forces" (Sec. VI), reproduced on the simulated facility of
`orbhls.Scenario`. Regenerate everything (figures, numbers and this file) with orbhls
installed with the `validation` extra (`pip install ".[validation]"`, matplotlib):

```
python3 scripts/make_validation.py                          # full, writes docs/
python3 -m orbhls.validation --quick --out /tmp/validation  # shortened runs and sweeps
```

This file was generated in {mode} mode: {len(results)} runs, {len(stopped)} of which did not reach
their end. Every number below is printed by the command; every figure is drawn from the time
series and the summaries these runs return. Conventions: twists [v; ω] and wrenches [f; n]
linear first; 𝒥 is the momentum map in the inertial frame, e1–e3 its linear and e4–e6 its
angular components; J_bᵀF_e is the F/T wrench moved to {{B}}.

## Claims of the paper against what orbhls measured

The status follows a rule on the measured values, given with each claim in
`python/orbhls/validation/claims.py`.

| claim | in the paper | the paper shows | orbhls measured | status | why |
|---|---|---|---|---|---|
{claims_table(claims, measured)}

{body}
## Runs that did not reach their end

The safety supervisor stops a run at the first latched fault (the summary's `faults`), e.g. a
measured joint velocity beyond the URDF's limit; such runs count as failed above (their numbers
are not used) unless a section says otherwise.

{stopped_txt}

## How the runs were made

- Each run is `orbhls.Scenario.from_dict(config, base_dir="assets/scenarios").run(method)` on
  a shipped scenario read with `tomllib`, with the stated keys changed (durations, `sensors.*`,
  `facility.errors.*`, `facility.friction.*`, `facility.arm_urdf`, `facility.vehicle_body.*`,
  `hls.*`, `dt`, `push`). Theorem 1's known, different arm is the only file written: a copy of
  the LWR-4's URDF with the link masses, centres of mass and inertias scaled, as
  `facility.arm_urdf` (no scenario key changes the HLS's model of the facility arm).
- "Ideal sensors": `sensors.encoder_noise = encoder_resolution = ft_*_noise = ft_*_bias =
  ft_*_threshold = 0`, `velocity_cutoff_hz = vehicle_twist_cutoff_hz = 1e6`,
  `measurement_delay = 0`.
  "Exact facility": `facility.errors.* = 0` and zero friction.
- Time series are those `Scenario.run` returns (the HLS's `momentum`, `base_twist`,
  `base_pose`, `locked_velocity`, `q`; `facility_momentum`, `plant_qd`; `tau_hat`, `f_b_hat`;
  `f_e_measured`, `contact`; the reference's `ref_*`). J_bᵀF_e is `f_e_measured` moved to {{B}}
  by the base columns of the end-effector's body Jacobian (`orbhls.Model.frame_jacobian_batch`
  of the orbital robot) at the measured joints `q`.
- Numbers come from the summary (`momentum_drift_free`, `tracking_error`,
  `tracking_error_total`, `contact`, `facility_momentum_drift_free`, `reference`, `faults`).
"""


def summary_value(r: Result | None, f) -> float:
    """``f(summary)`` of a run that reached its end, else NaN."""
    return f(r.summary) if r is not None and r.ok else math.nan


def sweep_cell(r: Result, fns) -> str:
    """A sweep table cell: the values ``f(summary)`` for ``f`` in ``fns`` joined by " / ", or
    when the run stopped early, its stop time."""
    if not r.ok:
        return f"stopped at {r.error.split('t = ')[1].split(' s')[0]} s" if r.stopped else "failed"
    return " / ".join(fmt(summary_value(r, f)) for f in fns)


def sweep_row(label: str, results: list[Result], fns) -> str:
    return f"| {label} | " + " | ".join(sweep_cell(r, fns) for r in results) + " |"
