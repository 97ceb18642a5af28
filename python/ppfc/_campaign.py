"""Randomised closed-loop campaigns (docs/simulation.md "Campaigns"), serial or on Dask.

Run i of a campaign is drawn from a generator seeded by (seed, i) alone, so the runs can
be computed anywhere and in any order: with a dask.distributed Client, each run is one
task, and the table equals the serial one.
"""
import json
import os

from . import _ppfc


class Campaign:
    """The outcome of ppfc.campaign.

    runs: list of CampaignRun (index order); csv: campaign.csv's text (one row per run);
    summary: campaign.json as a dict; table: the table ``ppfc campaign`` prints.
    """

    def __init__(self, runs, options):
        self.runs = runs
        self.options = options
        tables = _ppfc.campaign_tables(runs, options)
        self.csv = tables["csv"]
        self.summary = json.loads(tables["json"])
        self.table = tables["table"]
        self._json = tables["json"]

    def write(self, out):
        """Writes campaign.csv, campaign.json and the scenario of every failed run
        (run-<i>.json), as ``ppfc campaign --out``."""
        os.makedirs(out, exist_ok=True)
        with open(os.path.join(out, "campaign.csv"), "w") as f:
            f.write(self.csv)
        with open(os.path.join(out, "campaign.json"), "w") as f:
            f.write(self._json)
        for r in self.runs:
            if r.failure:
                _ppfc.campaign_replay(self.options, r.index).save(
                    os.path.join(out, "run-%d.json" % r.index))

    def __repr__(self):
        s = self.summary
        return "<ppfc.Campaign %d runs, %d completed>" % (len(self.runs), s.get("completed", 0))


def _run_one(options, index):
    """One Dask task: run `index` of the campaign `options` (a plain dict)."""
    return _ppfc.campaign_run(options, index)


def campaign(runs=10, seed=1, *, client=None, out=None, **options):
    """Runs a randomised campaign and returns a Campaign.

    runs, seed: as ``ppfc campaign --runs --seed``. Options (keywords): solver ('gpsqp'),
    max_translation_mm (3), max_rotation_deg (2), faults (True), segment_switching
    (None: the scenario's), robot_from (a Scenario: another arm), limit_binding_share
    (0.3), max_duration (0: the full 120 s; > 0 caps each run's simulated time).

    client: a dask.distributed Client; each run is then one task on its workers (the
    result is the same as without). out: a folder for campaign.csv, campaign.json and
    the failed runs' scenarios.
    """
    opts = dict(options, runs=int(runs), seed=int(seed))
    if client is None:
        results = [_ppfc.campaign_run(opts, i) for i in range(opts["runs"])]
    else:
        indices = list(range(opts["runs"]))
        futures = client.map(_run_one, [opts] * len(indices), indices, pure=False)
        results = client.gather(futures)
    result = Campaign(results, opts)
    if out is not None:
        result.write(out)
    return result
