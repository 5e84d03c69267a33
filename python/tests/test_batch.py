"""orbhls.Model batched calls: equal to a loop of single calls, argument checks, the GIL."""

import sys
import threading

import numpy as np
import orbhls
import pytest
from conftest import TOOL, random_pose, random_q

MODELS = ["fixed", "floating"]


def close(a, b, rtol=1e-12):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape, (a.shape, b.shape)
    scale = max(1.0, float(np.max(np.abs(b))) if b.size else 1.0)
    err = float(np.max(np.abs(a - b))) if a.size else 0.0
    assert err <= rtol * scale, f"max abs error {err:.3e} > {rtol:.1e} x {scale:.3e}"


def states(model, rng, n):
    """n random states (q, v, a, tau), one per row."""
    q = np.array([random_q(rng, model) for _ in range(n)]).reshape(n, model.nq)
    v = rng.uniform(-1.0, 1.0, (n, model.nv))
    a = rng.uniform(-2.0, 2.0, (n, model.nv))
    tau = rng.uniform(-20.0, 20.0, (n, model.nv))
    return q, v, a, tau


def poses(rng, n):
    return np.array([random_pose(rng) for _ in range(n)]).reshape(n, 4, 4)


@pytest.fixture(params=MODELS)
def model(request):
    return request.getfixturevalue(request.param)


def assert_same_error(batch_call, single_call, match):
    """The batched call raises the single call's exception class, with `match` in it."""
    with pytest.raises(Exception) as single:
        single_call()
    with pytest.raises(type(single.value), match=match) as batch:
        batch_call()
    assert type(batch.value) is type(single.value)


# --- equal to a loop of single calls -----------------------------------------------------------


@pytest.mark.parametrize("base", ["none", "one", "per_state"])
def test_rnea_and_aba_batch_equal_single_calls(model, rng, base):
    n = 25
    q, v, a, tau = states(model, rng, n)
    if base == "none":
        gs, kw = [None] * n, {}
    elif base == "one":
        g = random_pose(rng)
        gs, kw = [g] * n, {"base_pose": g}
    else:
        gs = poses(rng, n)
        kw = {"base_pose": gs}
    got = model.rnea_batch(q, v, a, **kw)
    assert got.shape == (n, model.nv) and got.dtype == np.float64
    close(got, [model.rnea(q[k], v[k], a[k], base_pose=gs[k]) for k in range(n)])
    got = model.aba_batch(q, v, tau, **kw)
    assert got.shape == (n, model.nv) and got.dtype == np.float64
    close(got, [model.aba(q[k], v[k], tau[k], base_pose=gs[k]) for k in range(n)])


def test_base_pose_matters_with_gravity(floating, rng):
    # The per-state poses reach the algorithm: different poses, different base wrenches.
    q, v, a, _ = states(floating, rng, 2)
    q[1], v[1], a[1] = q[0], v[0], a[0]
    tau = floating.rnea_batch(q, v, a, base_pose=poses(rng, 2))
    assert np.max(np.abs(tau[0] - tau[1])) > 1.0


def test_crba_batch_equals_single_calls(model, rng):
    n = 20
    q = states(model, rng, n)[0]
    got = model.crba_batch(q)
    assert got.shape == (n, model.nv, model.nv) and got.dtype == np.float64
    close(got, [model.crba(q[k]) for k in range(n)])
    close(got, np.swapaxes(got, 1, 2))


@pytest.mark.parametrize("frame", [TOOL, "link_3"])
def test_frame_jacobian_batch_equals_single_calls(model, rng, frame):
    n = 20
    q = states(model, rng, n)[0]
    got = model.frame_jacobian_batch(q, frame)
    assert got.shape == (n, 6, model.nv) and got.dtype == np.float64
    close(got, [model.frame_jacobian(q[k], frame) for k in range(n)])


def test_batch_consistency_aba_inverts_rnea(model, rng):
    q, v, a, _ = states(model, rng, 10)
    tau = model.rnea_batch(q, v, a)
    close(model.aba_batch(q, v, tau), a, rtol=1e-9)
    m = model.crba_batch(q)
    tau0 = model.rnea_batch(q, v, np.zeros_like(a))
    close(np.einsum("kij,kj->ki", m, a) + tau0, tau, rtol=1e-10)


def test_results_are_fresh_c_contiguous_arrays(fixed, rng):
    q, v, a, _ = states(fixed, rng, 4)
    for out in (
        fixed.rnea_batch(q, v, a),
        fixed.crba_batch(q),
        fixed.frame_jacobian_batch(q, TOOL),
    ):
        assert out.dtype == np.float64 and out.flags.c_contiguous and out.flags.writeable
        assert not np.shares_memory(out, q)


def test_successive_calls_of_every_size_and_after_errors(model, rng):
    # The input copies of a call reuse the memory of the previous one: results stay those of
    # their own call, whatever came before (larger or smaller batches, per-state poses, errors),
    # and earlier results are not overwritten by later calls.
    big_q, big_v, big_a, _ = states(model, rng, 40)
    g = poses(rng, 40)
    first = model.rnea_batch(big_q, big_v, big_a, base_pose=g)
    kept = first.copy()
    bad = big_v.copy()
    bad[7, 1] = np.nan
    with pytest.raises(ValueError, match=r"^v: non-finite value nan at index \(7, 1\)$"):
        model.rnea_batch(big_q, bad, big_a, base_pose=g)
    wrong = g.copy()
    wrong[3, 0, 0] += 0.1
    with pytest.raises(ValueError, match=r"^base_pose\[3\]: "):
        model.aba_batch(big_q, big_v, big_a, base_pose=wrong)
    for n in (3, 40, 1, 17):
        q, v, a, tau = states(model, rng, n)
        close(model.rnea_batch(q, v, a), [model.rnea(q[k], v[k], a[k]) for k in range(n)])
        close(
            model.aba_batch(q, v, tau, base_pose=g[:n]),
            [model.aba(q[k], v[k], tau[k], base_pose=g[k]) for k in range(n)],
        )
        close(model.crba_batch(q), [model.crba(q[k]) for k in range(n)])
        close(
            model.frame_jacobian_batch(q, TOOL),
            [model.frame_jacobian(q[k], TOOL) for k in range(n)],
        )
    assert np.array_equal(first, kept)
    close(first, [model.rnea(big_q[k], big_v[k], big_a[k], base_pose=g[k]) for k in range(40)])


# --- array-likes ---------------------------------------------------------------------------------


def test_non_contiguous_and_array_like_inputs(fixed, rng):
    n = 9
    q, v, a, _ = states(fixed, rng, n)
    want = fixed.rnea_batch(q, v, a)
    wide = np.zeros((n, 2 * fixed.nq))
    wide[:, ::2] = q
    strided = wide[:, ::2]
    assert not strided.flags.c_contiguous
    close(fixed.rnea_batch(strided, np.asfortranarray(v), a[::-1][::-1]), want)
    close(fixed.rnea_batch(q.tolist(), tuple(map(tuple, v)), list(a)), want)
    # Integer and float32 arrays convert like in the single calls.
    qi = np.zeros((3, fixed.nq), dtype=np.int64)
    close(fixed.crba_batch(qi), [fixed.crba(qi[k]) for k in range(3)])
    a32 = a.astype(np.float32)
    close(fixed.rnea_batch(q, v, a32), fixed.rnea_batch(q, v, a32.astype(np.float64)))
    close(fixed.rnea_batch(q, v, a32), [fixed.rnea(q[k], v[k], a32[k]) for k in range(n)])


def test_broadcast_inputs(fixed, rng):
    q, v, a, _ = states(fixed, rng, 1)
    got = fixed.rnea_batch(
        np.broadcast_to(q[0], (4, fixed.nq)),
        np.broadcast_to(v[0], (4, fixed.nv)),
        np.repeat(a, 4, 0),
    )
    close(got, np.repeat(fixed.rnea_batch(q, v, a), 4, 0))
    # A broadcast view far larger than any memory is refused, not copied.
    huge = np.broadcast_to(q[0], (2**50, fixed.nq))
    with pytest.raises(MemoryError, match="^q: cannot copy"):
        fixed.crba_batch(huge)


def test_zero_size_batch(model):
    nq, nv = model.nq, model.nv
    q, v = np.zeros((0, nq)), np.zeros((0, nv))
    assert model.rnea_batch(q, v, v).shape == (0, nv)
    assert model.aba_batch(q, v, v).shape == (0, nv)
    assert model.rnea_batch(q, v, v, base_pose=np.zeros((0, 4, 4))).shape == (0, nv)
    assert model.crba_batch(q).shape == (0, nv, nv)
    assert model.frame_jacobian_batch(q, TOOL).shape == (0, 6, nv)


# --- argument checks -----------------------------------------------------------------------------


def test_shape_errors_name_the_argument_and_shape(model, rng):
    nq, nv = model.nq, model.nv
    q, v, a, tau = states(model, rng, 5)
    with pytest.raises(ValueError, match=rf"^q: expected shape \(N, {nq}\), got \({nq},\)$"):
        model.rnea_batch(q[0], v, a)
    with pytest.raises(ValueError, match=rf"^q: expected shape \(N, {nq}\), got \(5, {nq + 1}\)$"):
        model.crba_batch(np.zeros((5, nq + 1)))
    with pytest.raises(ValueError, match=rf"^q: expected shape \(N, {nq}\), got \(1, 5, {nq}\)$"):
        model.frame_jacobian_batch(q[None], TOOL)
    with pytest.raises(ValueError, match=rf"^v: expected shape \(5, {nv}\), got \(4, {nv}\)$"):
        model.rnea_batch(q, v[:4], a)
    with pytest.raises(ValueError, match=rf"^a: expected shape \(5, {nv}\), got \(5, {nv - 1}\)$"):
        model.rnea_batch(q, v, a[:, 1:])
    with pytest.raises(ValueError, match=rf"^tau: expected shape \(5, {nv}\), got \(6, {nv}\)$"):
        model.aba_batch(q, v, np.vstack([tau, tau[:1]]))
    with pytest.raises(
        ValueError, match=r"^base_pose: expected shape \(4, 4\) or \(5, 4, 4\), got \(4, 4, 4\)$"
    ):
        model.rnea_batch(q, v, a, base_pose=np.zeros((4, 4, 4)))
    with pytest.raises(TypeError, match=rf"^v: expected an array of shape \(5, {nv}\), got None$"):
        model.aba_batch(q, None, tau)


def test_shape_errors_are_the_single_calls_class(fixed, rng):
    q, v, a, _ = states(fixed, rng, 3)
    assert_same_error(
        lambda: fixed.rnea_batch(q[:, 1:], v, a), lambda: fixed.rnea(q[0, 1:], v[0], a[0]), "^q: "
    )
    assert_same_error(lambda: fixed.crba_batch([["x"] * 7]), lambda: fixed.crba(["x"] * 7), "^q: ")
    assert_same_error(
        lambda: fixed.crba_batch(q.astype(complex)),
        lambda: fixed.crba(q[0].astype(complex)),
        "^q: ",
    )


def test_non_finite_inputs_behave_like_single_calls(model, rng):
    q, v, a, tau = states(model, rng, 6)
    q[3, 2] = np.nan
    assert_same_error(
        lambda: model.rnea_batch(q, v, a),
        lambda: model.rnea(q[3], v[3], a[3]),
        r"^q: non-finite value nan at index \(3, 2\)$",
    )
    q[3, 2] = 0.0
    tau[5, 0] = -np.inf
    assert_same_error(
        lambda: model.aba_batch(q, v, tau),
        lambda: model.aba(q[5], v[5], tau[5]),
        r"^tau: non-finite value -inf at index \(5, 0\)$",
    )
    g = poses(rng, 6)
    g[4, 1, 3] = np.nan
    assert_same_error(
        lambda: model.rnea_batch(q, v, a, base_pose=g),
        lambda: model.rnea(q[4], v[4], a[4], base_pose=g[4]),
        r"^base_pose: non-finite value nan at index \(4, 1, 3\)$",
    )


def test_non_rigid_base_pose_names_the_state(fixed, rng):
    q, v, a, _ = states(fixed, rng, 3)
    g = poses(rng, 3)
    g[2, 0, 0] += 0.1
    assert_same_error(
        lambda: fixed.rnea_batch(q, v, a, base_pose=g),
        lambda: fixed.rnea(q[2], v[2], a[2], base_pose=g[2]),
        r"^base_pose\[2\]: expected a 4x4 homogeneous transform",
    )


def test_unknown_frame(fixed, rng):
    q = states(fixed, rng, 2)[0]
    with pytest.raises(orbhls.OrbhlsError, match="unknown frame 'nope'"):
        fixed.frame_jacobian_batch(q, "nope")
    with pytest.raises(TypeError, match="^frame: expected a str"):
        fixed.frame_jacobian_batch(q, 3)


# --- threads -------------------------------------------------------------------------------------


def test_concurrent_batches_on_one_model(fixed, rng):
    q, v, a, tau = states(fixed, rng, 2000)
    want_rnea, want_aba = fixed.rnea_batch(q, v, a), fixed.aba_batch(q, v, tau)
    got = {}

    def work(key, f, *args):
        for _ in range(5):
            got[key] = f(*args)

    threads = [
        threading.Thread(target=work, args=("rnea", fixed.rnea_batch, q, v, a)),
        threading.Thread(target=work, args=("aba", fixed.aba_batch, q, v, tau)),
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    close(got["rnea"], want_rnea)
    close(got["aba"], want_aba)


def test_batch_releases_the_gil(fixed, rng):
    """A second Python thread runs while a batch is inside its loop.

    Deterministic in both directions, no timing involved. With a huge switch interval the
    interpreter never forces the running thread to hand over the GIL, so the watcher thread,
    woken by `go` just before the call, can run Python code only where the main thread
    releases the GIL itself: in the batch's loop, or later in `join`. It records whether the
    main thread was inside the call (`inside`). A batch holding the GIL therefore always
    fails the test; a releasing one passes as soon as the watcher is scheduled before the
    loop ends, which the retries make certain.
    """
    q, v, a, _ = states(fixed, rng, 20000)
    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        seen = []
        for _ in range(50):
            inside, go = [False], threading.Event()
            record = []

            def watch(go=go, record=record, inside=inside):
                go.wait()
                record.append(inside[0])

            t = threading.Thread(target=watch)
            t.start()  # returns once the watcher waits on `go`, with the GIL released
            inside[0] = True
            go.set()
            fixed.rnea_batch(q, v, a)
            inside[0] = False
            t.join()
            seen.extend(record)
            if record == [True]:
                break
    finally:
        sys.setswitchinterval(old)
    assert seen[-1] is True, f"the watcher never ran during a batch ({len(seen)} tries)"
