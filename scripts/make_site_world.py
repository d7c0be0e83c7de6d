#!/usr/bin/python3
"""Writes worlds/site.yaml: a 200 m x 200 m x 20 m industrial site (two buildings with doorways,
an outdoor rack yard, a container yard and a strip of trees), for the big-site runs of
docs/performance.md. Deterministic: the trees and containers come from a seeded generator.

Usage: /usr/bin/python3 scripts/make_site_world.py > worlds/site.yaml
"""
import math
import random

WALL = 0.3          # wall thickness, m
DOOR_W, DOOR_H = 2.4, 3.0


def box(cx, cy, cz, sx, sy, sz, yaw=0.0):
    extra = f", yaw: {yaw:.3f}" if yaw else ""
    return (f"  - {{type: box, center: [{cx:.2f}, {cy:.2f}, {cz:.2f}], "
            f"size: [{sx:.2f}, {sy:.2f}, {sz:.2f}]{extra}}}")


def cylinder(cx, cy, r, h):
    return f"  - {{type: cylinder, center: [{cx:.2f}, {cy:.2f}, {h / 2:.2f}], radius: {r:.2f}, height: {h:.2f}}}"


def wall_x(x0, x1, y, h, doors):
    """A wall along x from x0 to x1 at y, with doorways centred at the given x."""
    out, start = [], x0
    for d in sorted(doors):
        a, b = d - DOOR_W / 2, d + DOOR_W / 2
        if a > start:
            out.append(box((start + a) / 2, y, h / 2, a - start, WALL, h))
        out.append(box(d, y, (DOOR_H + h) / 2, DOOR_W, WALL, h - DOOR_H))  # lintel
        start = b
    if x1 > start:
        out.append(box((start + x1) / 2, y, h / 2, x1 - start, WALL, h))
    return out


def wall_y(y0, y1, x, h, doors):
    out, start = [], y0
    for d in sorted(doors):
        a, b = d - DOOR_W / 2, d + DOOR_W / 2
        if a > start:
            out.append(box(x, (start + a) / 2, h / 2, WALL, a - start, h))
        out.append(box(x, d, (DOOR_H + h) / 2, WALL, DOOR_W, h - DOOR_H))
        start = b
    if y1 > start:
        out.append(box(x, (start + y1) / 2, h / 2, WALL, y1 - start, h))
    return out


def building(x0, y0, x1, y1, h, doors_s, doors_n, doors_w, doors_e):
    out = []
    out += wall_x(x0, x1, y0, h, doors_s)
    out += wall_x(x0, x1, y1, h, doors_n)
    out += wall_y(y0, y1, x0, h, doors_w)
    out += wall_y(y0, y1, x1, h, doors_e)
    out.append(box((x0 + x1) / 2, (y0 + y1) / 2, h + 0.15, x1 - x0 + WALL, y1 - y0 + WALL, 0.3))
    return out


def main():
    rng = random.Random(20261224)
    obstacles = [box(0, 0, -0.25, 240, 240, 0.5)]  # ground slab under the whole site
    # Building A: a warehouse of 40 x 30 x 8 m with shelving inside and a partition wall.
    obstacles += building(-70, 20, -30, 50, 8.0, [-60, -40], [-50], [35], [28, 42])
    for k, y in enumerate([25, 30, 35, 40, 45]):
        obstacles.append(box(-58 + (k % 2), y, 2.0, 14, 1.0, 4.0))
        obstacles.append(box(-40 - (k % 2), y, 2.0, 10, 1.0, 4.0))
    # Building B: offices of 30 x 30 x 6 m, four rooms behind doorways.
    obstacles += building(30, -60, 60, -30, 6.0, [45], [38, 52], [-45], [-50])
    obstacles += wall_x(30, 60, -45, 6.0, [37, 53])
    obstacles += wall_y(-60, -30, 45, 6.0, [-52, -38])
    # Outdoor rack yard: rows of pallet racks 4.5 m tall.
    for row in range(6):
        y = 25 + 9 * row
        for seg in range(3):
            obstacles.append(box(25 + 22 * seg, y, 2.25, 16, 1.2, 4.5))
    # Container yard: stacks of one or two containers.
    placed = []
    while len(placed) < 40:
        x, y = rng.uniform(-80, -10), rng.uniform(-85, -15)
        if any(math.hypot(x - a, y - b) < 8.0 for a, b in placed):
            continue
        placed.append((x, y))
        yaw = rng.choice([0.0, math.pi / 2]) + rng.uniform(-0.1, 0.1)
        stack = rng.choice([1, 1, 2])
        obstacles.append(box(x, y, 1.3 * stack, 6.1, 2.45, 2.6 * stack, yaw))
    # Trees along the east and north edges.
    trees = []
    while len(trees) < 120:
        if rng.random() < 0.5:
            x, y = rng.uniform(70, 97), rng.uniform(-95, 95)
        else:
            x, y = rng.uniform(-95, 65), rng.uniform(70, 97)
        if any(math.hypot(x - a, y - b) < 4.0 for a, b in trees):
            continue
        trees.append((x, y))
        obstacles.append(cylinder(x, y, rng.uniform(0.2, 0.45), rng.uniform(8.0, 16.0)))
    # Light poles along the site's roads.
    for k in range(-4, 5):
        obstacles.append(cylinder(20 * k + 5, 5, 0.15, 10.0))
        obstacles.append(cylinder(5, 20 * k + 5, 0.15, 10.0))

    print("# A 200 m x 200 m x 20 m industrial site: a warehouse and an office building with")
    print("# doorways, an outdoor rack yard, a container yard, trees and light poles, open to the")
    print("# sky on a ground slab. Written by scripts/make_site_world.py (do not edit by hand).")
    print("name: site")
    print("bounds: {min: [-100, -100, 0], max: [100, 100, 20]}")
    print("start: {position: [0, -2, 1.5], yaw: 0}")
    print("obstacles:")
    print("\n".join(obstacles))


if __name__ == "__main__":
    main()
