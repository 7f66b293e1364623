"""``fit_many`` (issue 11): same results as one ``fit`` per curve, serially, on a
process pool and on a local Dask cluster; bad curves keep their ElasticaError
in place; bad arguments are refused up front."""

import concurrent.futures
import pickle

import numpy as np
import pytest

from freecad_elastica.engine import ElasticaError, fit, fit_many
from freecad_elastica.engine import batch
from freecad_elastica.engine.examples import bezier_points

NAMES = ["C-shallow", "S-symmetric", "C-deep", "S-asymmetric", "S-steep", "nearly-circular"]
GOOD = [bezier_points(name, 200) for name in NAMES]
NAN = bezier_points("C-shallow", 50)
NAN[7, 1] = np.nan
#: curves with bad ones among them (too few points; a NaN; not numbers, which
#: fit_many cannot convert and so rejects in this process instead of sending)
CURVES = (GOOD[:2] + [[(0.0, 0.0), (1.0, 1.0)]] + GOOD[2:4] + [NAN] + GOOD[4:]
          + [[["a", "b"]] * 5])
BAD_SLOTS = {2: "at least 4 distinct points", 5: "NaN", 8: "number pairs"}


@pytest.fixture(scope="module")
def one_by_one():
    """``fit`` called on each curve (the ElasticaError in place of a bad one)."""
    out = []
    for curve in CURVES:
        try:
            out.append(fit(curve))
        except ElasticaError as exc:
            out.append(exc)
    return out


#: Dask's nanny by default sets OMP/MKL/OPENBLAS_NUM_THREADS=1 in its workers
#: (and in this process's os.environ).  A fit's last bits depend on the BLAS
#: thread count (the symmetric C-shallow even flips to its mirror-image
#: parametrization), so the workers here keep this process's environment.
SAME_ENV = {"distributed.nanny.pre-spawn-environ": {"MALLOC_TRIM_THRESHOLD_": 65536}}


@pytest.fixture(scope="module")
def dask_executor():
    distributed = pytest.importorskip("distributed")
    import dask
    with dask.config.set(SAME_ENV):
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                           dashboard_address=None)
    client = distributed.Client(cluster)
    yield client.get_executor()
    client.close()
    cluster.close()


def _assert_same(results, expected):
    assert isinstance(results, list)
    assert len(results) == len(expected) == len(CURVES)
    for i, (got, want) in enumerate(zip(results, expected)):
        if i in BAD_SLOTS:
            assert isinstance(got, ElasticaError), (i, got)
            assert BAD_SLOTS[i] in str(got)
            assert str(got) == str(want)
            continue
        assert not isinstance(got, BaseException), (i, got)
        assert type(got.elastica) is type(want.elastica)
        assert np.array_equal(got.elastica.params, want.elastica.params), i
        assert got.R4 == want.R4
        assert got.max_distance == want.max_distance


def test_serial_equals_one_by_one(one_by_one):
    _assert_same(fit_many(CURVES), one_by_one)


def test_generator_input_and_options(one_by_one):
    """Any iterable is accepted; the options reach every fit."""
    curves = GOOD[:2]
    got = fit_many((c for c in curves), fix_endpoints=True, max_iter=60)
    for res, curve in zip(got, curves):
        want = fit(curve, fix_endpoints=True, max_iter=60)
        assert res.fix_endpoints
        assert np.array_equal(res.elastica.params, want.elastica.params)
    assert fit_many([]) == []


def test_process_pool_equals_serial(one_by_one):
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        results = fit_many(CURVES, executor=pool)
    _assert_same(results, one_by_one)


@pytest.mark.filterwarnings("ignore:make_current is deprecated:DeprecationWarning")
def test_dask_cluster_equals_serial(one_by_one, dask_executor):
    _assert_same(fit_many(CURVES, executor=dask_executor), one_by_one)


def test_results_and_errors_pickle(one_by_one):
    for item in one_by_one:
        back = pickle.loads(pickle.dumps(item))
        if isinstance(item, ElasticaError):
            assert type(back) is ElasticaError and str(back) == str(item)
        else:
            assert back.elastica == item.elastica and back.R4 == item.R4


def test_chunks_cover_every_curve_once():
    for n in [1, 2, 5, 17, 36, 100, 1001]:
        chunks = batch._chunks(list(range(n)))
        assert sorted(i for c in chunks for i in c) == list(range(n))
        assert max(len(c) for c in chunks) <= batch.MAX_CHUNK
    assert len(batch._chunks(list(range(36)))) >= 8  # ≥ 4 per worker on 2 workers


def test_unknown_option_is_refused():
    with pytest.raises(ElasticaError) as info:
        fit_many(GOOD[:1], fix_endpoint=True)
    message = str(info.value)
    assert "'fix_endpoint'" in message
    for name in ["fix_endpoints", "fix_tangents", "start", "max_iter", "tangents"]:
        assert name in message


@pytest.mark.parametrize("executor", [object(), "pool", 4])
def test_non_executor_is_refused(executor):
    with pytest.raises(ElasticaError, match="executor"):
        fit_many(GOOD[:1], executor=executor)


def test_non_iterable_curves_are_refused():
    with pytest.raises(ElasticaError, match="iterable"):
        fit_many(42)


def test_other_exceptions_become_internal_errors(monkeypatch, internal_errors):
    """Only ElasticaError is kept in place; a bug anywhere else stops the batch with the
    entry point's internal-error report, the bug chained as its cause (issue 12)."""
    def broken(points, **options):
        raise RuntimeError("bug")

    monkeypatch.setattr(batch, "fit", broken)
    with pytest.raises(ElasticaError, match="internal error in fit_many") as info:
        fit_many(GOOD[:2])
    assert isinstance(info.value.__cause__, RuntimeError)
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        with pytest.raises(ElasticaError, match="internal error in fit_many") as info:
            fit_many(GOOD[:2], executor=pool)
    assert str(info.value.__cause__) == "bug"
    assert len(internal_errors) == 2
    internal_errors.clear()   # provoked on purpose
