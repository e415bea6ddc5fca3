"""vipro.Simulation: step by step, the same bits as a run; views that never dangle."""
import gc

import numpy as np
import pytest

import vipro
from conftest import lossy, ring, second_order


def test_stepping_gives_the_runs_rows(scenes):
    scene = ring(network={"delay": 20}, gain={"mode": "adaptive"}, steps=120)
    r = vipro.run(scene)
    sim = vipro.Simulation(scene)
    assert sim.k == 0 and sim.state.tobytes() == r.states[0].tobytes()
    for k in range(1, 121):
        assert sim.step() == 1
        assert sim.k == k
        assert sim.state.tobytes() == r.states[k].tobytes()
        assert sim.gain == r.gain[k] and sim.disagreement == r.disagreement[k]
        assert list(sim.robots) == list(r.robots)
        for name, values in sim.robots.items():  # the same fields as Result.robots, the same bits
            assert values.tobytes() == r.robots[name][k].tobytes(), (name, k)
    assert sim.finished and sim.step(5) == 0
    assert sim.metrics()["convergence_step"] == r.metrics["convergence_step"]
    assert sim.robots["x"].shape == (6,)
    assert "step 120 of 120" in repr(sim)


def test_views_are_read_only_and_keep_the_simulation_alive(scenes):
    sim = vipro.Simulation(ring(steps=50))
    sim.step(3)
    view, delayed = sim.state, sim.delayed
    copy = view.copy()
    assert not view.flags.writeable and not view.flags.owndata
    with pytest.raises(ValueError):
        view[0] = 0.0
    del sim
    gc.collect()
    assert view.tobytes() == copy.tobytes()  # the simulation lives as long as a view of it
    assert np.isfinite(delayed).all()


def test_two_dimensional_views_and_set_state(scenes):
    scene = second_order(steps=30)
    sim = vipro.Simulation(scene)
    assert sim.state.shape == (8, 2) and sim.velocity.shape == (8, 2)
    assert sim.state[1, 1] == 3.0  # agent 1's y, from [initial] values
    sim.step(2)
    moved = np.zeros((8, 2))
    sim.set_state(moved)
    assert (sim.state == 0.0).all() and sim.disagreement == 0.0
    with pytest.raises(ValueError, match="expected 8 x 2 values"):
        sim.set_state(np.zeros(3))


def test_the_delayed_row_is_the_state_d_steps_ago(scenes):
    scene = ring(steps=40, physics={"enabled": False})
    r = vipro.run(scene)
    sim = vipro.Simulation(scene)
    sim.step(25)
    assert sim.delayed.tobytes() == r.states[15].tobytes()
    assert vipro.Simulation(lossy(steps=5)).delayed is None


def test_a_robot_placed_and_a_target_held_between_steps():
    sim = vipro.Simulation(ring(steps=400))
    sim.step(5)
    sim.place_robot(2, 0.25, -0.5, theta=1.0)
    assert (sim.robots["x"][2], sim.robots["y"][2]) == pytest.approx((0.25, -0.5), abs=1e-6)
    assert sim.robots["theta"][2] == pytest.approx(1.0, abs=1e-6)
    sim.hold_target(3, (0.4, 0.3))
    sim.step(300)
    assert (sim.robots["target_x"][3], sim.robots["target_y"][3]) == (0.4, 0.3)
    assert np.hypot(sim.robots["x"][3] - 0.4, sim.robots["y"][3] - 0.3) < 0.05  # it drove there
    sim.hold_target(3, None)
    sim.step(1)
    assert (sim.robots["target_x"][3], sim.robots["target_y"][3]) != (0.4, 0.3)
    with pytest.raises(ValueError, match="no robot 9"):
        sim.place_robot(9, 0.0, 0.0)
    plain = vipro.Simulation(ring(physics={"enabled": False}))
    with pytest.raises(RuntimeError, match="no robots"):
        plain.hold_target(0, (0.0, 0.0))


def test_a_links_loss_set_between_steps():
    scene = ring(steps=300, physics={"enabled": False})
    plain = vipro.run(scene)
    sim = vipro.Simulation(scene, adjustable_loss=True)
    sim.step(100)
    assert sim.state.tobytes() == plain.states[100].tobytes()  # the per-link machinery: the same bits
    assert sim.delayed is None
    sim.set_link_loss(0, 1, 1.0)  # agent 1 hears nothing more from agent 0
    sim.step(200)
    m = sim.metrics()["network"]
    assert m["lost"] == 200 and m["links"][2] == {"from": 0, "to": 1, "loss_rate": 200 / 301,
                                                   "max_age": m["links"][2]["max_age"],
                                                   "mean_age": m["links"][2]["mean_age"]}
    assert sim.state.tobytes() != plain.states[300].tobytes()
    with pytest.raises(ValueError, match="no link 0 -> 3"):
        sim.set_link_loss(0, 3, 0.5)
    with pytest.raises(ValueError, match="in \\[0, 1\\]"):
        sim.set_link_loss(0, 1, 1.5)
    with pytest.raises(RuntimeError, match="adjustable_loss=True"):
        vipro.Simulation(scene).set_link_loss(0, 1, 0.5)


def test_robot_poses_are_float64_arrays_of_box2ds_float32_values():
    # docs/robots.md "Precision of the poses": vipro's poses and sim.robots are float64, and their
    # source is Box2D 2.4.1's float32 bodies, so a pose is a float32 value widened, never more exact
    sim = vipro.Simulation(ring(steps=50))
    half = np.sqrt(0.5)
    sim.place_robot(0, half, 0.0, theta=0.3)
    assert all(values.dtype == np.float64 for values in sim.robots.values())
    assert {"v", "omega"} <= set(sim.robots)
    assert sim.robots["x"][0] == float(np.float32(half)) != half  # 0.70710676908493042
    sim.step(20)
    for name in ("x", "y", "theta"):
        values = sim.robots[name]
        assert np.array_equal(values.astype(np.float32).astype(np.float64), values), name
