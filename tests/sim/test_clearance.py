import numpy as np

from prosip.robot.kinematics import frame_pose, pinocchio_model
from prosip.robot.platform import build_platform
from prosip.sim.clearance import link_hits

PLATFORM = build_platform()


def _q_path(n: int) -> np.ndarray:
    """The neutral configuration with joint 1 turning by 2 rad over n samples."""
    q = np.repeat(PLATFORM.neutral[None], n, axis=0)
    q[:, 2] += np.linspace(0.0, 2.0, n)
    return q


def test_link_hits_finds_a_vertex_inside_the_elbow_and_nothing_elsewhere() -> None:
    model = pinocchio_model(PLATFORM)
    q = _q_path(50)
    elbow = frame_pose(model, model.createData(), q[30], "iiwa_link_4")
    # one vertex at the centre of link 4's cylinder at sample 30, the others far away
    centre = elbow @ np.array([0.0, 0.056, 0.025, 1.0])
    vertices = np.vstack([centre[:3], [[3.0, 3.0, 3.0], [-3.0, 2.0, 0.0]]])
    result = link_hits(PLATFORM, q, vertices, stride=1)
    assert result.hits[30]
    assert "iiwa_link_4" in result.links
    # the vertex is 0.29 m from joint 1's axis, which turns 41 mrad a sample: 17 samples away
    # it is 0.2 m from where it was, beyond the bounding sphere of any link's cylinder
    assert not result.hits[:13].any() and not result.hits[-3:].any()


def test_link_hits_leave_the_sponge_and_its_plate_to_the_simulation() -> None:
    model = pinocchio_model(PLATFORM)
    q = _q_path(5)
    tcp = frame_pose(model, model.createData(), q[0], "tcp")
    inside_sponge = tcp @ np.array([0.0, 0.0, -0.01, 1.0])
    result = link_hits(PLATFORM, q, inside_sponge[None, :3], stride=1)
    assert not result.hits.any() and result.links == ()


def test_link_hits_checks_every_stride_th_sample() -> None:
    result = link_hits(PLATFORM, _q_path(25), np.array([[5.0, 5.0, 5.0]]), stride=10)
    np.testing.assert_array_equal(result.samples, [0, 10, 20])
