#!/usr/bin/python3
"""Writes hall80.yaml: an 80 m x 80 m x 5 m warehouse hall (the big hall of docs/performance.md):
shelving rows with gaps to pass, roof pillars and crates, enclosed. The layout repeats the built-in
hall's (worlds/hall.yaml) over four times its floor.

Usage: /usr/bin/python3 examples/hall80/make_hall80.py > examples/hall80/hall80.yaml
"""


def box(cx, cy, cz, sx, sy, sz, yaw=0.0):
    extra = f", yaw: {yaw:.2f}" if yaw else ""
    return (f"  - {{type: box, center: [{cx:.2f}, {cy:.2f}, {cz:.2f}], "
            f"size: [{sx:.2f}, {sy:.2f}, {sz:.2f}]{extra}}}")


def cylinder(cx, cy, r, h):
    return f"  - {{type: cylinder, center: [{cx:.2f}, {cy:.2f}, {h / 2:.2f}], radius: {r:.2f}, height: {h:.2f}}}"


def main():
    out = []
    # Shelving rows 3 m tall every 7 m, each of three runs with 2.5 m gaps to pass.
    for y in range(-35, 36, 7):
        if y == 0:
            continue  # the main aisle
        for cx, sx in ((-27.0, 22.0), (0.0, 26.0), (27.0, 22.0)):
            out.append(box(cx, y, 1.5, sx, 1.0, 3.0))
    # Roof pillars between the rows.
    for x in range(-30, 31, 15):
        for y in (-24.5, -10.5, 10.5, 24.5):
            out.append(cylinder(x, y, 0.35, 5.0))
    # Crates in the main aisle and the cross aisles.
    for k, (x, y) in enumerate([(-20, -2), (-6, 2.5), (9, -1.5), (22, 2), (-38, 12), (38, -12)]):
        out.append(box(x, y, 0.6, 1.6, 1.2, 1.2, 0.3 if k % 2 else -0.4))
    print("# An 80 m x 80 m x 5 m hall: shelving rows, roof pillars and crates, enclosed. Written by")
    print("# examples/hall80/make_hall80.py (do not edit by hand).")
    print("name: hall80")
    print("bounds: {min: [-40, -40, 0], max: [40, 40, 5]}")
    print("enclosed: true")
    print("start: {position: [0, 0, 1], yaw: 0}")
    print("obstacles:")
    print("\n".join(out))


if __name__ == "__main__":
    main()
