"""Scenarios, ppfc.simulate and the OCP evaluation against the C++ program: the same
scenario file run by `ppfc simulate --no-timing` and by ppfc.simulate(timing=False) must
write identical files and report the same figures."""
import csv
import json

import numpy as np
import pytest

import ppfc

SHORT = {"name": "short", "simulation": {"duration": 1.5, "settling_time": 0.5}}


@pytest.fixture
def short_scenario(tmp_path):
    s = ppfc.Scenario().patched(SHORT)
    path = tmp_path / "short.json"
    s.save(str(path))
    return path


def test_simulate_writes_what_the_cli_writes(tmp_path, short_scenario, run_cli):
    run_cli("simulate", "--scenario", short_scenario, "--out", tmp_path / "cli", "--no-timing",
            "--quiet", ok=(0, 3))
    sim = ppfc.simulate(str(short_scenario), out=str(tmp_path / "py"), timing=False)
    for name in ["summary.json", "log.csv", "scenario.json", "path.csv"]:
        assert (tmp_path / "py" / name).read_text() == (tmp_path / "cli" / name).read_text(), name
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert sim.summary == cli_summary
    assert sim.summary["periods"] == 151 and sim.outcome == "timeout" and not sim.completed
    for key in ["lateral_error_mm", "axis_misalignment_deg", "layer_height_error_mm"]:
        assert sim.summary[key]["rms"] > 0
    # The arrays hold the log's columns.
    with open(tmp_path / "cli" / "log.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(sim.log["time"]) == len(rows) == 151
    np.testing.assert_allclose(sim.log["lateral_error"],
                               [float(r["lateral_error"]) for r in rows], rtol=1e-9, atol=1e-15)
    assert sim.log["q"].shape == (151, 7) and sim.log["position"].shape == (151, 3)
    assert sim.log["mode"][-1] == "normal"
    # The arc length advances: the loop is moving along the path.
    assert sim.log["arc_length"][-1] > sim.log["arc_length"][0] + 0.004


def test_scenario_round_trips_and_patches(tmp_path):
    s = ppfc.Scenario()
    d = s.to_dict()
    assert d["name"] == "bioprinting"
    again = ppfc.Scenario.from_dict(d)
    assert again.to_json() == s.to_json()
    p = s.patched({"ocp": {"v_d": 0.004}, "name": "slow", "simulation": {"settling_time": 1}})
    assert p.to_dict()["ocp"]["v_d"] == 0.004 and p.name == "slow"
    assert s.to_dict()["ocp"]["v_d"] == d["ocp"]["v_d"]  # the original is unchanged
    p.duration = 2.0
    p.solver = "ipopt"
    p.save(str(tmp_path / "s.json"))
    loaded = ppfc.Scenario.load(str(tmp_path / "s.json"))
    assert loaded.duration == 2.0 and loaded.solver == "ipopt"
    assert loaded.to_json() == p.to_json()
    import pickle
    assert pickle.loads(pickle.dumps(p)).to_json() == p.to_json()


def test_scenario_errors_name_the_key(tmp_path):
    with pytest.raises(ppfc.ScenarioError, match=r"ocp\.v_dd"):
        ppfc.Scenario().patched({"ocp": {"v_dd": 1.0}})
    with pytest.raises(ppfc.ScenarioError, match="simulation.duration"):
        ppfc.Scenario().duration = -1.0
    bad = tmp_path / "bad.json"
    bad.write_text('{"ocp": {"hp": "eight"}}')
    with pytest.raises(ppfc.ScenarioError, match=r"bad\.json.*ocp\.hp"):
        ppfc.Scenario.load(str(bad))
    with pytest.raises(ppfc.ScenarioError, match=r'controller: unknown value "pid"'):
        ppfc.simulate(ppfc.Scenario(), controller="pid")


def test_ocp_evaluation_equals_ocp_eval(source_dir, run_cli_json):
    path = source_dir / "scenarios" / "ocp_problem.json"
    ref = run_cli_json("ocp", "eval", "--problem", path)
    ocp = ppfc.OcpProblem.load(str(path))
    e = ocp.evaluate()
    assert e["hp"] == ref["hp"] == ocp.horizon
    assert e["terms"].keys() == ref["terms"].keys()
    for k, v in ref["terms"].items():
        assert e["terms"][k] == pytest.approx(v, rel=1e-12, abs=1e-300)
    assert e["total"] == pytest.approx(ref["total"], rel=1e-12)
    np.testing.assert_allclose(e["gradient"], ref["gradient"], rtol=1e-12, atol=1e-12)
    assert e["segments"] == ref["segments"]
    np.testing.assert_allclose(e["tool_positions"], ref["tool_positions"], rtol=0, atol=1e-15)
    # Another mu moves the total: the evaluation is live, not the file's numbers.
    assert ocp.evaluate(ocp.mu + 0.1)["total"] != e["total"]
    with pytest.raises(ValueError, match="mu: expected"):
        ocp.evaluate(np.zeros(3))
    # Its NLP solved by both backends: the same optimum, below the file's point.
    f = [ppfc.make_solver(name).solve(ocp.problem) for name in ("gpsqp", "ipopt")]
    assert all(r.status == "converged" for r in f), [r.message for r in f]
    assert f[0].objective == pytest.approx(f[1].objective, rel=1e-8)
    assert f[0].objective < e["total"]
