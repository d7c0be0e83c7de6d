"""The Python module against known answers: the hover energy, a mission flown by a policy written
in Python, the CLI's fields and messages. Run by `make test`:

    PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python
"""
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import eaae

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FIXED = {"mission": {"decision_latency_s": 0.05}}


def hover(seconds=10.0, n=1001):
    t = np.linspace(0.0, seconds, n)
    p = np.zeros((n, 3))
    p[:, 2] = 1.0
    return dict(t=t, position=p, velocity=np.zeros((n, 3)), acceleration=np.zeros((n, 3)),
                yaw=np.zeros(n))


def test_hover_energy_is_the_reference():
    e = eaae.predict_energy(**hover())
    assert e["energy_j"] == pytest.approx(1231.0, rel=0.02)
    assert set(e) == {"energy_j", "duration_s", "mean_power_w", "peak_power_w",
                      "max_position_error_m", "energy_exact_j", "rotor_saturated", "diverged"}
    assert not e["diverged"]


def test_energy_equals_the_cli(tmp_path):
    h = hover(4.0, 401)
    h["position"][:, 0] = np.linspace(0.0, 2.0, 401)
    h["velocity"][:, 0] = 0.5
    csv = tmp_path / "line.csv"
    with open(csv, "w") as f:
        f.write("t,x,y,z,vx,vy,vz,ax,ay,az,yaw\n")
        for i in range(401):
            row = [h["t"][i], *h["position"][i], *h["velocity"][i], *h["acceleration"][i], h["yaw"][i]]
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    cli = os.environ.get("EAAE_CLI", os.path.join(ROOT, "build", "bin", "eaae"))
    out = subprocess.run([cli, "energy", "--trajectory", str(csv), "--json"], capture_output=True,
                         text=True, check=True).stdout
    import json
    assert eaae.predict_energy(**h)["energy_j"] == pytest.approx(json.loads(out)["energy_j"], rel=1e-4)


def test_a_configs_plant_flies_the_trajectory_beside_the_prediction():
    model = eaae.predict_energy(**hover(10.0, 1001), config={})
    assert model["plant"]["energy_j"] == pytest.approx(model["energy_exact_j"], rel=1e-9)
    # 0.15 kg the model does not know: the hover of m + 0.15 kg (156.2 W), as the CLI's test.
    loaded = eaae.predict_energy(**hover(10.0, 1001), config={"plant": {"payload_kg": 0.15}})
    assert loaded["plant"]["mean_power_w"] == pytest.approx(156.2, rel=0.01)
    assert loaded["plant"]["prediction_relative_error"] == pytest.approx(123.1 / 156.2 - 1, abs=0.01)
    assert loaded["energy_j"] == pytest.approx(model["energy_j"], rel=1e-12)  # the model's, unchanged
    with pytest.raises(eaae.InputError, match="not both"):
        eaae.predict_energy(**hover(), config={}, quadrotor="q.yaml")
    with pytest.raises(eaae.InputError, match="plant.payload_kg"):
        eaae.predict_energy(**hover(), config={"plant": {"payload_kg": 99}})


def test_bad_arrays_raise_with_the_name():
    h = hover()
    h["position"] = h["position"][:, :2]
    with pytest.raises(eaae.InputError, match="position: must have shape"):
        eaae.predict_energy(**h)


def test_world_and_errors_carry_the_cli_messages():
    w = eaae.load_world("pillars")
    lo, hi = w.bounds
    assert list(lo) == [-11, -11, 0] and list(hi) == [11, 11, 2.5]
    assert w.raycast([0, 0, 1], [0, 0, -1]) == pytest.approx(1.0)
    with pytest.raises(eaae.InputError, match="no such world file or built-in world"):
        eaae.load_world("nowhere")
    with pytest.raises(ValueError, match="unknown policy 'best'"):
        eaae.run_mission(world="simple", policy="best")
    with pytest.raises(eaae.InputError, match="unknown key"):
        eaae.run_mission(world="simple", config={"mission": {"max_tim_s": 5}})


def test_decide_gives_the_cli_candidates():
    d = eaae.decide(world="simple", seed=1)
    assert d["status"] == "ok" and d["chosen"] is not None
    assert len(d["candidates"]) >= 3
    assert {"cluster_size", "viewpoint", "predicted_energy_j", "status"} <= set(d["candidates"][0])


seen = []


def gain_per_energy(candidates, state):
    assert candidates, "never an empty list"
    assert all(c["status"] == "ok" and None not in c.values() for c in candidates)
    assert state["position"].shape == (3,)
    seen.append(len(candidates))
    return int(np.argmax([c["cluster_size"] / c["predicted_energy_j"] for c in candidates]))


def test_a_python_policy_flies_a_whole_mission(tmp_path):
    s = eaae.run_mission(world="simple", policy=gain_per_energy, seed=1,
                         config={"mission": {"max_time_s": 600}}, out=str(tmp_path / "run"))
    assert s["policy"] == "gain_per_energy"
    assert s["collisions"] == 0
    assert s["termination"] in ("complete", "unreachable")
    assert s["explored_fraction"] > 0.9
    assert len(seen) == s["decisions"] or len(seen) > 0
    tl = s["timeline"]
    assert tl["t"].shape == tl["power_w"].shape and tl["t"][-1] == pytest.approx(s["explore_time_s"], abs=0.2)
    run = eaae.read_run(str(tmp_path / "run"))
    assert run["summary"]["policy"] == "gain_per_energy"
    assert np.allclose(run["timeline"]["t"], tl["t"], atol=1e-3)
    assert "gain_per_energy" in eaae.policies()


def test_a_builtin_policy_by_name_equals_the_cli(tmp_path):
    import json
    s = eaae.run_mission(world="simple", policy="eaae", seed=2, config={**FIXED, "mission": {
        "decision_latency_s": 0.05, "max_time_s": 60}})
    cli = os.environ.get("EAAE_CLI", os.path.join(ROOT, "build", "bin", "eaae"))
    with open(tmp_path / "c.yaml", "w") as f:
        f.write("mission: {decision_latency_s: 0.05, max_time_s: 60}\n")
    subprocess.run([cli, "run", "--world", "simple", "--seed", "2", "--no-picture", "--config",
                    str(tmp_path / "c.yaml"), "--out", str(tmp_path / "cli")], check=True,
                   capture_output=True)
    c = json.load(open(tmp_path / "cli" / "summary.json"))
    for k in ("energy_j", "distance_m", "explored_fraction", "decisions"):
        assert s[k] == pytest.approx(c[k], rel=1e-9), k


def test_a_plants_wind_and_mass_come_back_as_timeline_arrays():
    s = eaae.run_mission(world="simple", seed=1, config={
        "mission": {"decision_latency_s": 0.05, "max_time_s": 12},
        "plant": {"wind_W_mps": [2, -1, 0], "payload_kg": 0.1,
                  "payload_events": [{"t_s": 6, "delta_kg": -0.1}]}})
    tl = s["timeline"]
    assert np.all(tl["wind_x"] == 2.0) and np.all(tl["wind_y"] == -1.0)
    air = np.hypot(np.hypot(tl["vx"] - 2.0, tl["vy"] + 1.0), tl["vz"])
    assert np.allclose(tl["airspeed"], air, atol=1e-9)
    before, after = tl["t"] < 5.99, tl["t"] > 6.01
    assert np.allclose(tl["mass_kg"][before], 0.852) and np.allclose(tl["mass_kg"][after], 0.752)
    # A still plant has neither.
    still = eaae.run_mission(world="simple", seed=1, config={"mission": {"max_time_s": 3}})
    assert "wind_x" not in still["timeline"] and "mass_kg" not in still["timeline"]


def test_a_policy_error_ends_the_mission_and_is_raised():
    def broken(candidates, state):
        raise RuntimeError("policy bug")
    with pytest.raises(RuntimeError, match="policy bug"):
        eaae.run_mission(world="simple", policy=broken, config={"mission": {"max_time_s": 60}})

    def out_of_range(candidates, state):
        return len(candidates)
    with pytest.raises(ValueError, match="an index into the"):
        eaae.run_mission(world="simple", policy=out_of_range, config={"mission": {"max_time_s": 60}})


def test_the_gil_is_released_while_a_mission_flies():
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.01)
    th = threading.Thread(target=tick)
    th.start()
    t0 = time.monotonic()
    eaae.run_mission(world="simple", config={"mission": {"max_time_s": 40}})
    wall = time.monotonic() - t0
    done.set()
    th.join()
    assert wall > 0.3
    assert len(ticks) > 0.5 * wall / 0.01  # the other thread kept running


def test_ctrl_c_interrupts_a_mission():
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        eaae.run_mission(world="pillars", config={"mission": {"max_time_s": 3000}})
    assert time.monotonic() - t0 < 20


def test_ctrl_c_reaches_the_step_at_once_and_leaves_pythons_handler():
    before = signal.getsignal(signal.SIGINT)
    assert before is signal.default_int_handler
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        eaae.run_mission(world="pillars", config={"mission": {"max_time_s": 3000}})
    timer.join()
    assert time.monotonic() - t0 < 5
    assert signal.getsignal(signal.SIGINT) is before
    with pytest.raises(KeyboardInterrupt):  # Python's own handler again
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(2)
    # A handler of the user's keeps the signal: the mission runs on to its end.
    seen = []
    signal.signal(signal.SIGINT, lambda *_: seen.append(1))
    try:
        timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
        timer.start()
        r = eaae.run_mission(world="simple", config={"mission": {"max_time_s": 5}})
        timer.join()
        assert r["termination"] == "time_limit"
        assert seen == [1]
    finally:
        signal.signal(signal.SIGINT, before)


def test_the_example_policy_runs():
    env = dict(os.environ, PYTHONPATH=os.path.dirname(eaae.__file__))
    r = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "gain_per_energy_policy.py"),
                        "simple", "1"], capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "simple / gain_per_energy" in r.stdout


def test_read_run_gives_none_for_nulls_and_names_a_damaged_file(tmp_path):
    import json
    d = tmp_path / "run"
    d.mkdir()
    # As the SPEC writes them: no landing, no usable candidate.
    (d / "summary.json").write_text(json.dumps(
        {"world": "simple", "sorties": [{"soc_at_landing": None, "predicted_soc_at_landing": None}]}))
    (d / "decisions.json").write_text(json.dumps([{"t": 0.0, "chosen": None, "candidates": []}]))
    run = eaae.read_run(str(d))
    assert run["summary"]["sorties"][0]["soc_at_landing"] is None
    assert run["summary"]["sorties"][0]["predicted_soc_at_landing"] is None
    assert run["decisions"][0]["chosen"] is None
    (d / "decisions.json").write_text('[{"t": 0.0, "cho')
    with pytest.raises(ValueError, match="decisions.json"):
        eaae.read_run(str(d))
