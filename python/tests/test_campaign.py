"""ppfc.campaign serially and on Dask: run i depends on (seed, i) only, so the table of a
campaign spread over a LocalCluster's two workers equals the serial one; CampaignRun
pickles without loss (what a worker in another process returns)."""
import pickle

import pytest

import ppfc

# faults=False: an injected budget_overrun sets a wall-clock solve deadline (4 periods),
# which a cold first solve on a loaded machine can miss; without it nothing depends on
# the clock.
OPTIONS = dict(runs=2, seed=7, max_duration=0.4, limit_binding_share=0.0, faults=False)


@pytest.fixture(scope="module")
def serial():
    return ppfc.campaign(**OPTIONS)


def test_serial_campaign_has_a_row_per_run(serial, tmp_path):
    assert [r.index for r in serial.runs] == [0, 1]
    assert len(serial.csv.strip().splitlines()) == 1 + 2
    assert serial.summary["runs"] == 2
    assert all(r.started for r in serial.runs), [r.message for r in serial.runs]
    assert serial.runs[0].summary["duration_s"] == pytest.approx(0.4, abs=0.011)
    # Run 1 alone is run 1 of the campaign (no dependence on N or the other runs).
    one = ppfc.campaign_run(dict(OPTIONS), 1)
    assert ppfc.Campaign([serial.runs[0], one], dict(OPTIONS)).csv == serial.csv
    serial.write(str(tmp_path / "out"))
    assert (tmp_path / "out" / "campaign.csv").read_text() == serial.csv


def test_campaign_run_pickles_without_loss(serial):
    copies = [pickle.loads(pickle.dumps(r)) for r in serial.runs]
    assert ppfc.Campaign(copies, dict(OPTIONS)).csv == serial.csv
    assert copies[1].summary == serial.runs[1].summary


@pytest.mark.filterwarnings("ignore:make_current is deprecated:DeprecationWarning")
def test_dask_campaign_equals_serial(serial):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        spread = ppfc.campaign(client=client, **OPTIONS)
    assert spread.csv == serial.csv
    assert spread.summary == serial.summary


def test_unknown_option_is_refused():
    with pytest.raises(TypeError, match="unknown option \"rnus\""):
        ppfc.campaign(runs=1, rnus=3)
