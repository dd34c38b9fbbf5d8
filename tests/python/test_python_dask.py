"""The Dask path on a LocalCluster of two worker processes gives the local batch bit for bit
(values, status, errors), also with failing members and uneven chunks, and says so when a worker
runs another version of the package."""

from pathlib import Path

import numpy as np
import pytest
from distributed import Client, LocalCluster

import avalanche_simsol as av
import avalanche_simsol.dask as avd

# Most runs here leave the model's validity conditions: test_python_api.py tests the warnings.
pytestmark = pytest.mark.filterwarnings("ignore::avalanche_simsol.ValidityWarning")

FIG4 = dict(eps_x=0.5, eps_xy=1.0, xi=10.0, zeta_deg=40.0, phi_deg=35.0, delta_front_deg=35.0, delta_rear_deg=25.0, t_end=10.0, output_dt=0.1)
OUTPUTS = ["t", "x_c", "u_c", "g", "g_dot", "f", "f_dot", "mode"]


@pytest.fixture(scope="module")
def client():
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as c:
            yield c


@pytest.fixture(scope="module")
def members():
    rng = np.random.default_rng(13)
    n = 5_000
    params = {
        "eps_x": rng.uniform(0.05, 0.6, n),
        "xi": rng.lognormal(np.log(10.0), 1.0, n),
        "zeta_deg": rng.uniform(25.0, 60.0, n),
        "delta_rear_deg": rng.uniform(20.0, 34.0, n),
        "t_end": rng.uniform(1.0, 12.0, n),
    }
    params["zeta_deg"][::997] = 91.0  # invalid members
    return av.Scenario.dimensionless(**FIG4), params


def bits(a):
    return a.view(np.uint64) if a.dtype == np.float64 else a


def test_the_dask_batch_is_the_local_batch_bit_for_bit(client, members):
    base, params = members
    with pytest.warns(av.MemberFailureWarning):
        local = av.simulate_many(base, params, outputs=OUTPUTS, dimensionless=True)
    with pytest.warns(av.MemberFailureWarning):
        remote = avd.simulate_many(base, params, outputs=OUTPUTS, dimensionless=True, client=client, chunk=700, progress=True)
    assert 0 < len(local.errors) < local.members
    for name in OUTPUTS:
        assert np.array_equal(bits(local[name]), bits(remote[name])), name
    assert list(local["status"]) == list(remote["status"]) and local.errors == remote.errors
    assert np.array_equal(local.ok, remote.ok)


def test_the_dask_batch_with_the_default_chunks_is_the_local_batch(client, members):
    base, params = members
    small = {k: v[:2500] for k, v in params.items()}
    with pytest.warns(av.MemberFailureWarning):
        local = av.simulate_many(base, small, outputs=["x_c"], dimensionless=True)
        remote = avd.simulate_many(base, small, outputs=["x_c"], dimensionless=True, client=client)
    assert np.array_equal(bits(local["x_c"]), bits(remote["x_c"]))


def test_the_dask_batch_of_station_outputs_is_the_local_batch_bit_for_bit(client):
    dam = av.Scenario.from_toml(Path(__file__).resolve().parents[2] / "examples" / "physical_dam.toml")
    rng = np.random.default_rng(21)
    n = 600
    # Some members stop short of the dam (never reached: NaN, ok, noted), some fail (invalid).
    params = {"angle_deg": rng.uniform(30.0, 45.0, n), "voellmy_xi_m_per_s2": rng.uniform(300.0, 3000.0, n)}
    params["angle_deg"][::101] = 95.0
    outputs = ["dam.arrival_time_s", "dam.peak_pressure_pa", "dam_east_60m.peak_depth_m", "dam_line.volume_passed_m3", "runout_m", "front_m", "mode"]
    with pytest.warns(av.MemberFailureWarning):
        local = av.simulate_many(dam, params, outputs=outputs)
    with pytest.warns(av.MemberFailureWarning):
        remote = avd.simulate_many(dam, params, outputs=outputs, client=client, chunk=97)
    assert local.errors and local.notes and any("never reached" in v for v in local.notes.values())
    for name in outputs:
        assert np.array_equal(bits(local[name]), bits(remote[name])), name
    assert list(local.status) == list(remote.status) and local.errors == remote.errors and local.notes == remote.notes


def test_the_dask_batch_checks_its_arguments_on_the_client(client, members):
    base, params = members
    with pytest.raises(TypeError, match="unknown key `slope`"):
        avd.simulate_many(base, {"slope": [1.0]}, outputs=["x_c"], dimensionless=True, client=client)
    with pytest.raises(ValueError, match="`speed` is not an output"):
        avd.simulate_many(base, params, outputs=["speed"], dimensionless=True, client=client)
    with pytest.raises(ValueError, match="chunk = 0 is not a number of members"):
        avd.simulate_many(base, params, outputs=["x_c"], dimensionless=True, client=client, chunk=0)
    with pytest.raises(TypeError, match="chunk must be a number of members"):
        avd.simulate_many(base, params, outputs=["x_c"], dimensionless=True, client=client, chunk="big")


def test_a_worker_with_another_version_of_the_package_is_an_error(client, members, monkeypatch):
    base, params = members
    monkeypatch.setattr(av, "__version__", "0.0.0-client")
    with pytest.raises(RuntimeError, match=r"the workers run avalanche_simsol .*, this client 0.0.0-client"):
        avd.simulate_many(base, {"eps_x": params["eps_x"][:10]}, outputs=["x_c"], dimensionless=True, client=client)
