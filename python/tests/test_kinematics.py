"""ppfc.Chain: fk and jacobian against the C++ program's `ppfc fk` (same chain, printed
with full precision), against finite differences, and the URDF's own limits."""
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import ppfc

Q = np.array([0.3, -0.6, 0.2, -2.1, 0.4, 1.8, -0.7])
TOOL = (0.01, -0.02, 0.1, 0.1, -0.2, 0.3)


def test_fk_and_jacobian_equal_the_cli(run_cli_json):
    chain = ppfc.embedded_panda(tool=TOOL)
    ref = run_cli_json("fk", "--q", ",".join(repr(v) for v in Q), "--tool", *TOOL)
    p, r = chain.fk(Q)
    assert p.shape == (3,) and r.shape == (3, 3)
    np.testing.assert_allclose(p, ref["position"], rtol=0, atol=1e-15)
    np.testing.assert_allclose(r, ref["rotation"], rtol=0, atol=1e-15)
    np.testing.assert_allclose(r[:, 2], ref["axis"], rtol=0, atol=1e-15)
    np.testing.assert_allclose(chain.jacobian(Q), ref["jacobian"], rtol=0, atol=1e-14)


def test_urdf_file_equals_embedded_and_limits_are_the_urdfs(source_dir):
    urdf = source_dir / "robots" / "panda.urdf"
    chain = ppfc.Chain.from_urdf(str(urdf), "panda_link0", "panda_link8", tool=TOOL)
    embedded = ppfc.embedded_panda(tool=TOOL)
    for a, b in zip(chain.fk(Q), embedded.fk(Q)):
        np.testing.assert_array_equal(a, b)
    assert chain.num_joints == 7
    assert chain.joint_names == ["panda_joint%d" % i for i in range(1, 8)]
    joints = {j.get("name"): j.find("limit") for j in ET.parse(urdf).getroot().iter("joint")}
    lower = [float(joints[n].get("lower")) for n in chain.joint_names]
    upper = [float(joints[n].get("upper")) for n in chain.joint_names]
    velocity = [float(joints[n].get("velocity")) for n in chain.joint_names]
    np.testing.assert_array_equal(chain.position_lower, lower)
    np.testing.assert_array_equal(chain.position_upper, upper)
    np.testing.assert_array_equal(chain.velocity_limits, velocity)
    # The embedded chain carries the published acceleration limits (URDF has none).
    np.testing.assert_array_equal(embedded.acceleration_limits,
                                  [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0])
    tool = np.eye(4)
    tool[:3, 3] = [0.0, 0.0, 0.2]
    chain.set_tool(tool)
    np.testing.assert_array_equal(chain.tool, tool)


def test_jacobian_matches_finite_differences_of_fk():
    chain = ppfc.embedded_panda(tool=TOOL)
    J = chain.jacobian(Q)
    h = 1e-6
    for j in range(7):
        dq = np.zeros(7)
        dq[j] = h
        (pp, rp), (pm, rm) = chain.fk(Q + dq), chain.fk(Q - dq)
        np.testing.assert_allclose(J[:3, j], (pp - pm) / (2 * h), atol=1e-8)
        # Angular velocity column: skew part of dR/dq R^T.
        W = (rp - rm) / (2 * h) @ chain.fk(Q)[1].T
        np.testing.assert_allclose(J[3:, j], [W[2, 1], W[0, 2], W[1, 0]], atol=1e-7)


def test_errors_carry_the_cpp_messages(source_dir):
    with pytest.raises(ppfc.KinematicsError, match="no_such_link"):
        ppfc.Chain.from_urdf(str(source_dir / "robots" / "panda.urdf"), "panda_link0",
                             "no_such_link")
    with pytest.raises(ppfc.KinematicsError, match="expected 7 joint values, got 3"):
        ppfc.embedded_panda().fk(np.zeros(3))
    with pytest.raises(ppfc.KinematicsError, match="tool"):
        ppfc.embedded_panda(tool=(1.0, 2.0))
    assert issubclass(ppfc.KinematicsError, ppfc.Error)
    assert issubclass(ppfc.Error, RuntimeError)
