"""eaae.Mission: a mission stepped from Python, its state read, copied and flown on. Run by
`make test` with the module's other tests."""
import numpy as np
import pytest

import eaae

SHORT = {"mission": {"decision_latency_s": 0.05, "max_time_s": 25}}


def same_timeline(a, b):
    assert a.keys() == b.keys()
    for k in a:
        assert np.array_equal(a[k], b[k]), k


def test_stepping_to_the_end_gives_run_missions_timeline():
    whole = eaae.run_mission(world="simple", seed=1, config=SHORT)
    m = eaae.Mission(world="simple", seed=1, config=SHORT)
    s = m.state
    assert s["t"] == 0.0 and s["termination"] is None and s["soc"] is None
    assert m.candidates() == []
    events = []
    while m.state["termination"] is None:
        events.append(m.step())
    assert events[-1] == "end"
    assert "decision" in events or "goal_ended" in events
    r = m.result()
    assert r["termination"] == whole["termination"] == "time_limit"
    assert r["energy_j"] == whole["energy_j"]
    same_timeline(r["timeline"], whole["timeline"])
    assert m.step() == "end"  # nothing more to fly


def test_state_map_frontiers_and_candidates_mid_mission():
    m = eaae.Mission(world="simple", seed=1, config=SHORT)
    assert m.step(dt_s=5.0) == "time" or m.state["termination"] is None
    s = m.state
    assert s["t"] == pytest.approx(5.0, abs=2e-3)
    assert s["position"].shape == (3,) and s["energy_j"] > 5 * 100.0  # above hover power
    grid = m.map()
    assert grid.dtype == np.int8 and grid.ndim == 3
    assert set(np.unique(grid)) <= {-1, 0, 1}
    known = np.count_nonzero(grid >= 0) / grid.size
    assert known == pytest.approx(s["explored_fraction"], abs=1e-12)
    f = m.frontiers()
    assert f.ndim == 2 and f.shape[1] == 3 and len(f) > 0
    while m.step() not in ("decision", "end"):
        pass
    assert m.state["termination"] is None
    c = m.candidates()
    assert len(c) > 0 and {"viewpoint", "status", "predicted_energy_j"} <= set(c[0])
    with pytest.raises(ValueError, match="not ended"):
        m.result()
    with pytest.raises(ValueError, match="dt_s"):
        m.step(dt_s=-1.0)


def test_two_missions_stepped_alternately_fly_as_each_alone():
    alone = [eaae.run_mission(world="simple", seed=k, config=SHORT) for k in (1, 2)]
    a = eaae.Mission(world="simple", seed=1, config=SHORT)
    b = eaae.Mission(world="simple", seed=2, config=SHORT)
    while a.state["termination"] is None or b.state["termination"] is None:
        a.step()
        b.step()
    same_timeline(a.result()["timeline"], alone[0]["timeline"])
    same_timeline(b.result()["timeline"], alone[1]["timeline"])


def test_a_copy_mid_mission_and_the_original_end_alike():
    m = eaae.Mission(world="simple", seed=3, config=SHORT)
    m.step(dt_s=12.0)
    c = m.copy()
    m.step(dt_s=10.0)
    assert c.state["t"] == pytest.approx(12.0, abs=2e-3)  # the copy did not move
    assert m.state["explored_fraction"] > c.state["explored_fraction"]
    while m.step() != "end":
        pass
    while c.step() != "end":
        pass
    ra, rb = m.result(), c.result()
    assert ra["energy_j"] == rb["energy_j"]
    same_timeline(ra["timeline"], rb["timeline"])


def test_set_policy_decides_on_with_another_rule():
    chosen = []

    def first(candidates, state):
        chosen.append(len(candidates))
        return 0

    m = eaae.Mission(world="simple", seed=1, config=SHORT)
    m.step(dt_s=10.0)
    m.set_policy(first)
    while m.step() != "end":
        pass
    assert len(chosen) > 0
    assert m.result()["policy"] == "first"


def test_the_example_environment_steps_an_episode():
    import importlib.util
    import os
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    spec = importlib.util.spec_from_file_location(
        "env", os.path.join(root, "examples", "python", "env.py"))
    env_module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(env_module)
    env = env_module.ExplorationEnv(config=SHORT)
    obs, info = env.reset(seed=1)
    assert 0.0 < obs["explored_fraction"] < 1.0 and len(info["candidates"]) > 0
    rewards, done, steps = [], False, 0
    while not done:
        obs, reward, terminated, truncated, info = env.step(steps % 3)
        rewards.append(reward)
        done = terminated or truncated
        steps += 1
    assert truncated and info["termination"] == "time_limit"  # 40 s is not enough for simple
    assert max(rewards) > 0.0 and all(np.isfinite(rewards))
