#!/usr/bin/env python3
"""Writes figure8.csv: two laps of a figure eight (6 m x 3 m at 1.5 m height), rest to rest,
peak speed about 3 m/s, yaw turning with the direction of travel, sampled every 0.05 s."""
import math

T = 20.0      # s, whole flight
LAPS = 2
DT = 0.05


def phase(t):
    # Quintic smoothstep in time so the flight starts and ends at rest.
    s = min(max(t / T, 0.0), 1.0)
    return 2.0 * math.pi * LAPS * (10 * s**3 - 15 * s**4 + 6 * s**5)


def pos(t):
    u = phase(t)
    return (3.0 * math.sin(u), 1.5 * math.sin(2.0 * u), 1.5)


def deriv(f, t, h=1e-4):
    a, b = f(t - h), f(t + h)
    return tuple((y - x) / (2 * h) for x, y in zip(a, b))


def vel(t):
    return deriv(pos, t)


def acc(t):
    return deriv(vel, t)


def main():
    rows = ["t,x,y,z,vx,vy,vz,ax,ay,az,yaw"]
    n = int(round(T / DT))
    yaw_prev = 0.0
    for k in range(n + 1):
        t = k * DT
        p, v, a = pos(t), vel(t), acc(t)
        if k in (0, n):
            v = (0.0, 0.0, 0.0)
            a = (0.0, 0.0, 0.0)
        speed = math.hypot(v[0], v[1])
        yaw = math.atan2(v[1], v[0]) if speed > 0.3 else yaw_prev
        yaw_prev = yaw
        rows.append(",".join(f"{x:.6f}" for x in (t, *p, *v, *a, yaw)))
    with open("figure8.csv", "w") as f:
        f.write("\n".join(rows) + "\n")


if __name__ == "__main__":
    main()
