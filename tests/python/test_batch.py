"""porient.batch over a LocalCluster of two worker processes: per item results in order,
failures in their place, bit-identical to a serial loop with the same seeds (issue 16)."""

import os
import pathlib
import time

import numpy as np
import pytest

import porient

distributed = pytest.importorskip("distributed")
import porient.batch as pb  # noqa: E402

DATA = pathlib.Path(os.environ.get("PORIENT_TEST_DATA",
                                   pathlib.Path(__file__).parent.parent / "data"))


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as c:
        yield c


def serial(func, items, **options):
    """The loop the batch must equal: a result or the exception per item."""
    out = []
    for it in items:
        try:
            out.append(func(*it, **options))
        except Exception as e:  # noqa: BLE001
            out.append(e)
    return out


def same(a, b):
    """Bit-identical results: arrays equal exactly, dicts key by key, exceptions by type and
    message."""
    if isinstance(a, BaseException) or isinstance(b, BaseException):
        return type(a) is type(b) and str(a) == str(b)
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray):
        return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
    return a == b or (a != a and b != b)  # NaN == NaN here


def vgg(name, prefix, views):
    base = DATA / "vgg" / name
    nv = np.array([[-1 if t == "*" else int(t) for t in line.split()]
                   for line in open(base / "2D" / f"{prefix}nview-corners")])
    X = np.loadtxt(base / "3D" / f"{prefix}p3d")
    x = [np.loadtxt(base / "2D" / f"{prefix}{v:03d}.corners") for v in range(views)]
    return nv, X, x


def test_vgg_pairs_images_triplets(client):
    views = 6
    nv, X, x = vgg("model_house", "house.", views)
    pairs, images, triplets = [], [], []
    for i in range(views):
        m = nv[:, i] >= 0
        images.append((x[i][nv[m, i]], X[m]))
        for j in range(i + 1, min(i + 3, views)):
            m = (nv[:, i] >= 0) & (nv[:, j] >= 0)
            pairs.append((x[i][nv[m, i]], x[j][nv[m, j]]))
        if i + 2 < views:
            m = (nv[:, i] >= 0) & (nv[:, i + 1] >= 0) & (nv[:, i + 2] >= 0)
            triplets.append(tuple(x[k][nv[m, k]] for k in (i, i + 1, i + 2)))
    opts = dict(threshold=1.0, seed=5)
    got = pb.fundamental(pairs, client=client, chunk=3, **opts)
    assert same(got, serial(porient.ransac_fundamental, pairs, **opts))
    assert all(isinstance(r, tuple) and r[1]["n_inliers"] > 20 for r in got)
    got = pb.dlt(images, client=client, chunk=4, **opts)
    assert same(got, serial(porient.ransac_dlt, images, **opts))
    # triplets with fewer than 7 common points fail with TooFewError in their place
    got = pb.trifocal(triplets, client=client, chunk=2, **opts)
    assert same(got, serial(porient.ransac_trifocal, triplets, **opts))
    assert any(isinstance(r, tuple) for r in got)


def synthetic_pairs(count, n=16, seed=0):
    """count pairs of one two-camera scene, noise and 20% gross outliers; every 97th pair
    has 5 points (too few), every 211th a NaN."""
    rng = np.random.default_rng(seed)
    K = np.array([[700.0, 0, 320], [0, 700.0, 240], [0, 0, 1]])
    P1 = porient.compose_krx(K, np.eye(3), np.zeros(3))
    P2 = porient.compose_krx(K, porient.rotation_from_axis_angle([0.02, -0.08, 0.01]),
                             [1.0, 0.05, 0.1])
    pairs = []
    for k in range(count):
        X = rng.uniform(-1, 1, (n, 3)) + [0, 0, 5]
        x1, x2 = porient.project_points(P1, X), porient.project_points(P2, X)
        x1 = x1[:, :2] / x1[:, 2:] + rng.normal(0, 0.3, (n, 2))
        x2 = x2[:, :2] / x2[:, 2:] + rng.normal(0, 0.3, (n, 2))
        bad = rng.random(n) < 0.2
        x2[bad] = rng.uniform(0, 640, (int(bad.sum()), 2))
        if k % 97 == 50:
            x1, x2 = x1[:5], x2[:5]
        if k % 211 == 100:
            x1[3, 0] = np.nan
        pairs.append((x1, x2))
    return pairs, K


def test_block_of_2000_pairs(client):
    pairs, _ = synthetic_pairs(2000)
    opts = dict(threshold=1.5, seed=11, max_iterations=200)
    t0 = time.perf_counter()
    got = pb.fundamental(pairs, client=client, **opts)
    t_batch = time.perf_counter() - t0
    want = serial(porient.ransac_fundamental, pairs, **opts)
    assert len(got) == 2000 and same(got, want)
    short = [k for k in range(2000) if k % 97 == 50]
    nan = [k for k in range(2000) if k % 211 == 100]
    for k in short:
        assert isinstance(got[k], porient.TooFewError) and "x1: 5 points" in str(got[k])
    for k in nan:
        assert isinstance(got[k], porient.NonFiniteError), got[k]
    ok = [r for r in got if isinstance(r, tuple)]
    assert len(ok) == 2000 - len(set(short) | set(nan))
    print(f"2000 pairs on two workers: {t_batch:.2f} s")  # the speed-up: bench-python.py


def test_chunking_does_not_change_results(client):
    pairs, _ = synthetic_pairs(60, seed=3)
    a = pb.fundamental(pairs, client=client, chunk=1, threshold=1.5, seed=2)
    b = pb.fundamental(pairs, client=client, chunk=60, threshold=1.5, seed=2)
    c = pb.fundamental(pairs, client=client, threshold=1.5, seed=2)
    assert same(a, b) and same(a, c)
    d = pb.fundamental(pairs, client=client, threshold=1.5, seed=3)
    assert not same(a, d)  # the seed reaches the workers


def test_essential_and_relative_orientation(client):
    pairs, K = synthetic_pairs(40, n=30, seed=4)
    items = [(a, b, K, K) for a, b in pairs]
    opts = dict(threshold=1.5, seed=1)
    got = pb.essential(items, client=client, chunk=7, **opts)
    assert same(got, serial(porient.ransac_essential, items, **opts))
    ro = pb.relative_orientation(items, client=client, chunk=7, **opts)
    assert same(ro, serial(pb._relative, items, **opts))
    for r, e in zip(ro, got):
        if isinstance(e, BaseException):
            assert type(r) is type(e)
            continue
        E, R, T, info = r
        assert same(E, e[0]) and same(info, e[1])
        # the scene's base is (1, 0.05, 0.1), unit: T along it, R the scene's rotation (to
        # the narrow field of view's rotation–translation ambiguity: 30 points over ±140
        # pixels, 0.3 pixels of noise; measured up to 0.035)
        assert np.dot(T, np.array([1.0, 0.05, 0.1]) / np.linalg.norm([1.0, 0.05, 0.1])) > 0.99
        Rt = porient.rotation_from_axis_angle([0.02, -0.08, 0.01])
        assert np.linalg.norm(R - Rt) < 0.08


def test_empty_and_bad_chunk(client):
    assert pb.fundamental([], client=client) == []
    with pytest.raises(ValueError, match="chunk"):
        pb.fundamental([(np.zeros((8, 2)), np.zeros((8, 2)))], client=client, chunk=0)


def test_default_chunk():
    assert pb.default_chunk(2000, 2) == 250
    assert pb.default_chunk(10**6, 2) == 500
    assert pb.default_chunk(3, 8) == 1


def test_a_lost_task_reports_each_of_its_items(client):
    """A task whose result cannot come back (here: one that cannot be pickled) gives each
    of its items that failure; the other tasks give their results."""
    items = [(k,) for k in range(6)]
    got = pb.map_items(_unpicklable_for_4, items, client=client, chunk=3)
    assert got[:3] == [0, 1, 2]
    assert all(isinstance(r, BaseException) for r in got[3:]), got


class _Unpicklable:
    def __reduce__(self):
        raise TypeError("this result cannot be pickled")


def _unpicklable_for_4(k):
    return _Unpicklable() if k == 4 else k
