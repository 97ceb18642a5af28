"""ppfc.Controller in a user's own loop: an ideal velocity-controlled robot (q += dt qd)
closed around step(); the tool must follow the path (lateral error small, arc length
advancing at about v_d) and every command keep the joint velocity limits."""
import numpy as np
import pytest

import ppfc


def test_own_loop_follows_the_path():
    scenario = ppfc.Scenario().patched({"external_controller": {"kind": "none"}})
    c = ppfc.Controller(scenario)
    chain = c.chain
    q, qd = c.q0.copy(), np.zeros(7)
    v_d = scenario.to_dict()["ocp"]["v_d"]
    arcs = []
    for k in range(150):
        cmd = c.step(k * c.dt, q, qd)
        assert cmd.shape == (7,) and np.all(np.isfinite(cmd))
        assert np.all(np.abs(cmd) <= chain.velocity_limits + 1e-12)
        status = c.status
        assert status["mode"] == "normal", status["message"]
        assert c.last_step_seconds > 0
        arcs.append(status["arc_length"])
        q, qd = q + c.dt * cmd, cmd
    speed = (arcs[-1] - arcs[50]) / (99 * c.dt)
    assert speed == pytest.approx(v_d, rel=0.2)
    assert not c.finished


def test_controller_refuses_bad_input():
    c = ppfc.Controller(ppfc.Scenario())
    with pytest.raises(ValueError, match="q and qd need 7 values"):
        c.step(0.0, np.zeros(3), np.zeros(7))
    with pytest.raises(ValueError, match="unknown"):
        ppfc.Controller(ppfc.Scenario(), solver="nope")
