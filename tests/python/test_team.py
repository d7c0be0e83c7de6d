"""eaae.Team: a team of UAVs stepped from Python. Run by `make test` with the module's other
tests."""
import numpy as np
import pytest

import eaae

SHORT = {"mission": {"decision_latency_s": 0.05, "max_time_s": 20}}


def test_a_team_steps_to_its_end_and_gives_each_uavs_result():
    t = eaae.Team(world="simple", seed=1, config=SHORT, uavs=2)
    states = t.states
    assert len(states) == 2
    assert np.linalg.norm(states[0]["position"] - states[1]["position"]) == pytest.approx(2.0)
    assert t.step(dt_s=5.0) == "time"
    assert all(s["t"] == pytest.approx(5.0, abs=0.04) for s in t.states)
    with pytest.raises(ValueError, match="not ended"):
        t.result()
    assert t.step() == "end"
    r = t.result()
    assert r["uavs"] == 2 and len(r["per_uav"]) == 2 and len(r["uav_results"]) == 2
    assert r["link"]["messages_delivered"] == r["link"]["messages_sent"] > 0
    assert r["min_separation_m"] > 0.5
    assert r["energy_j"] == pytest.approx(sum(u["energy_j"] for u in r["uav_results"]))
    for u in r["uav_results"]:
        assert u["termination"] == "time_limit"
        assert u["timeline"]["t"][-1] == pytest.approx(20.0, abs=0.2)


def test_a_team_of_one_flies_run_missions_timeline():
    whole = eaae.run_mission(world="simple", seed=1, config=SHORT)
    t = eaae.Team(world="simple", seed=1, config=SHORT, uavs=1)
    t.step()
    r = t.result()["uav_results"][0]
    for k in whole["timeline"]:
        assert np.array_equal(r["timeline"][k], whole["timeline"][k]), k


def test_a_bad_team_size_is_a_value_error():
    with pytest.raises(ValueError, match="mission.uavs"):
        eaae.Team(world="simple", uavs=0)
