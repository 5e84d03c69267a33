"""Quantities derived from the time series of :meth:`orbhls.Scenario.run`."""

from __future__ import annotations

import numpy as np

import orbhls


def norm3(a: np.ndarray) -> np.ndarray:
    return np.linalg.norm(a, axis=1)


def position(pose: np.ndarray) -> np.ndarray:
    """The positions of poses of shape (N, 4, 4), shape (N, 3)."""
    return pose[:, :3, 3]


def rotation_angle(pose: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """The angle of ``R_ref^T R`` for poses of shape (N, 4, 4) (rad), shape (N,)."""
    r = np.einsum("nji,njk->nik", ref[:, :3, :3], pose[:, :3, :3])
    s = np.stack(
        [r[:, 2, 1] - r[:, 1, 2], r[:, 0, 2] - r[:, 2, 0], r[:, 1, 0] - r[:, 0, 1]], axis=1
    )
    return np.arctan2(0.5 * norm3(s), 0.5 * (np.trace(r, axis1=1, axis2=2) - 1.0))


def wrench_at_base(model: orbhls.Model, q: np.ndarray, f_e: np.ndarray, frame: str) -> np.ndarray:
    """``J_b^T F_e``: the wrench ``f_e`` at ``frame`` (in that frame) moved to the base {B}, for
    each row of ``q`` (N, nq) and ``f_e`` (N, 6); ``J_b`` is the base block of the body
    Jacobian of ``frame`` of the floating-base ``model``."""
    jac = model.frame_jacobian_batch(q, frame)[:, :, :6]
    return np.einsum("nij,ni->nj", jac, f_e)


def contact_windows(t: np.ndarray, active: np.ndarray) -> list[tuple[float, float]]:
    """The (start, end) times of the runs of ``active``."""
    a = active.astype(bool)
    out, start = [], None
    for ti, ai in zip(t, a, strict=True):
        if ai and start is None:
            start = ti
        elif not ai and start is not None:
            out.append((start, ti))
            start = None
    if start is not None:
        out.append((start, t[-1]))
    return out


def smooth(x: np.ndarray, n: int) -> np.ndarray:
    """Centred moving average over n samples (columns independently)."""
    k = np.ones(n) / n
    if x.ndim == 1:
        return np.convolve(x, k, mode="same")
    return np.column_stack([np.convolve(x[:, i], k, mode="same") for i in range(x.shape[1])])


def push_metrics(t, J, Jr, a, b):
    """Deviation of the linear momentum increment from the reference's over [a, b]: (max
    deviation relative to the reference's increment, final increment ratio, max deviation)."""
    i0, i1 = np.searchsorted(t, a), min(np.searchsorted(t, b), len(t) - 1)
    dev = (J[i0 : i1 + 1, :3] - J[i0, :3]) - (Jr[i0 : i1 + 1, :3] - Jr[i0, :3])
    ref = np.linalg.norm(Jr[i1, :3] - Jr[i0, :3])
    inc = np.linalg.norm(J[i1, :3] - J[i0, :3])
    e = float(np.max(norm3(dev)))
    return e / ref, inc / ref, e
