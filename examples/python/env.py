"""A reset/step environment in Gymnasium's shape over eaae.Mission, with no dependency beyond
numpy (Debian 12 has no Gymnasium). An episode is one mission; an action picks the selection
policy for the next decision (a meta-policy over eaae's rules), and the mission flies to the
decision after it.

    reward     = explored volume gained per kJ spent over the step (m^3/kJ)
    terminated = the mission ended (complete, unreachable, stuck, returned_home, ...)
    truncated  = it ended on its time limit or was interrupted

Run it:  PYTHONPATH=build/python /usr/bin/python3 examples/python/env.py
"""
import numpy as np

import eaae


class ExplorationEnv:
    """reset(seed) -> (observation, info); step(action) -> (observation, reward, terminated,
    truncated, info). action: an index into `policies`."""

    TRUNCATING = ("time_limit", "interrupted")

    def __init__(self, world="simple", policies=("eaae", "nearest", "classic"), config=None,
                 voxel_m=0.1):
        self.world = world
        self.policies = list(policies)
        self.config = config or {"mission": {"decision_latency_s": 0.05}}
        self.voxel_m3 = voxel_m ** 3
        self.mission = None

    def _observation(self):
        s = self.mission.state
        return {
            "position": s["position"],
            "velocity": s["velocity"],
            "yaw": s["yaw"],
            "explored_fraction": s["explored_fraction"],
            "energy_j": s["energy_j"],
            "frontier_voxels": len(self.mission.frontiers()),
        }

    def reset(self, seed=1):
        self.mission = eaae.Mission(world=self.world, policy=self.policies[0], seed=seed,
                                    config=self.config)
        self.volume_m3 = self.mission.map().size * self.voxel_m3
        self._step_to_decision()
        return self._observation(), {"candidates": self.mission.candidates()}

    def _step_to_decision(self):
        while self.mission.step() not in ("decision", "end"):
            pass

    def step(self, action):
        before = self.mission.state
        self.mission.set_policy(self.policies[int(action)])
        self._step_to_decision()
        after = self.mission.state
        gained_m3 = (after["explored_fraction"] - before["explored_fraction"]) * self.volume_m3
        spent_kj = max(1e-9, (after["energy_j"] - before["energy_j"]) / 1000.0)
        end = after["termination"]
        truncated = end in self.TRUNCATING
        terminated = end is not None and not truncated
        info = {"candidates": self.mission.candidates(), "termination": end}
        return self._observation(), gained_m3 / spent_kj, terminated, truncated, info


if __name__ == "__main__":
    env = ExplorationEnv(config={"mission": {"decision_latency_s": 0.05, "max_time_s": 120}})
    obs, info = env.reset(seed=1)
    rng = np.random.default_rng(1)
    total, steps, done = 0.0, 0, False
    while not done:
        obs, reward, terminated, truncated, info = env.step(rng.integers(len(env.policies)))
        total += reward
        steps += 1
        done = terminated or truncated
    print(f"{steps} decisions, {info['termination']}, explored "
          f"{100 * obs['explored_fraction']:.1f} %, mean reward {total / steps:.3f} m^3/kJ")
