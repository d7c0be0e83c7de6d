"""A selection policy in Python: the most frontier voxels per predicted joule, with a penalty on
the distance to fly, flown in a whole mission.

    PYTHONPATH=build/python /usr/bin/python3 examples/gain_per_energy_policy.py [world] [seed]
"""
import sys

import numpy as np

import eaae

DISTANCE_PENALTY_J_PER_M = 20.0  # what a metre of path costs on top of its predicted energy


def gain_per_energy(candidates, state):
    """candidates: the usable candidates as `eaae decide --json` shows them; state: the UAV's
    position, velocity, yaw and rotor speeds. Returns the index of the one to fly to."""
    def score(c):
        cost = c["predicted_energy_j"] + DISTANCE_PENALTY_J_PER_M * c["path_length_m"]
        return c["cluster_size"] / cost
    return int(np.argmax([score(c) for c in candidates]))


def main():
    world = sys.argv[1] if len(sys.argv) > 1 else "simple"
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    summary = eaae.run_mission(world=world, policy=gain_per_energy, seed=seed,
                               config={"mission": {"max_time_s": 600}})
    timeline = summary["timeline"]
    print(f"{world} / {summary['policy']}: {summary['termination']} after "
          f"{summary['explore_time_s']:.1f} s, explored {100 * summary['explored_fraction']:.1f} %, "
          f"{summary['energy_j'] / 1e3:.1f} kJ, peak power {timeline['power_w'].max():.0f} W")
    return 0 if summary["collisions"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
