"""Figures for eaae, drawn with matplotlib. The eaae binary carries this file and runs it with
Debian's python3 (EAAE_PYTHON overrides): `map DATA.json OUT.png` for one run's top-down picture,
`report DATA.json FIGDIR` for a batch's figures. Every PNG is written beside its target and
renamed, so a figure is whole or absent."""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

POLICY_COLORS = {"eaae": "#1b9e77", "nearest": "#d95f02", "classic": "#7570b3", "eaae-gain": "#e7298a"}


def color_of(policy, i):
    return POLICY_COLORS.get(policy, plt.cm.tab10(i % 10))


def save(fig, path):
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)


def draw_map(ax, d, with_colorbar=True):
    nx, ny = d["nx"], d["ny"]
    codes = d["cells"]
    grid = [[int(codes[j * nx + i]) for i in range(nx)] for j in range(ny)]
    x0, y0 = d["origin"]
    res = d["resolution_m"]
    extent = [x0, x0 + nx * res, y0, y0 + ny * res]
    cmap = ListedColormap(["#c8c8c8", "#ffffff", "#202020"])
    ax.imshow(grid, origin="lower", extent=extent, cmap=cmap, vmin=0, vmax=2, interpolation="nearest")
    xs, ys, ps = d["path_x"], d["path_y"], d["path_power_w"]
    sortie = d.get("path_sortie", [])
    if len(set(sortie)) > 1:
        # Each sortie's path in its own shade, beneath the power colouring.
        shades = plt.get_cmap("tab10")
        for k in sorted(set(sortie)):
            idx = [i for i, s in enumerate(sortie) if s == k]
            ax.plot([xs[i] for i in idx], [ys[i] for i in idx], color=shades((k - 1) % 10),
                    linewidth=6.0, alpha=0.35, solid_capstyle="round", label=f"sortie {k}", zorder=1)
    if len(xs) > 1:
        segs = [[(xs[k], ys[k]), (xs[k + 1], ys[k + 1])] for k in range(len(xs) - 1)]
        lc = LineCollection(segs, cmap="plasma", linewidths=2.0)
        lc.set_array(ps[:-1])
        ax.add_collection(lc)
        if with_colorbar:
            cb = ax.figure.colorbar(lc, ax=ax, fraction=0.046, pad=0.04)
            cb.set_label("electrical power (W)")
    dx, dy = d["decision_x"], d["decision_y"]
    ax.scatter(dx, dy, s=22, marker="o", facecolors="none", edgecolors="#00a0ff", linewidths=1.2,
               label="decision points", zorder=3)
    if d.get("tour"):
        tx, ty = zip(*d["tour"])
        ax.plot(tx, ty, linestyle="--", color="#00a000", linewidth=1.4, marker="o", markersize=3.5,
                label=f"tour planned at {d['tour_t']:.1f} s", zorder=4)
        for k, (x, y) in enumerate(d["tour"][1:], start=1):
            ax.annotate(str(k), (x, y), fontsize=6, color="#006000", xytext=(2, 2),
                        textcoords="offset points", zorder=4)
    if d.get("returns"):
        rx, ry = zip(*d["returns"])
        ax.scatter(rx, ry, s=60, marker="v", color="#ff8c00", edgecolors="black", linewidths=0.6,
                   label="return triggered", zorder=5)
    if "home" in d:
        ax.scatter([d["home"][0]], [d["home"][1]], s=110, marker="s", facecolors="none",
                   edgecolors="#00c000", linewidths=2.0, label="home", zorder=4)
    if xs:
        ax.scatter([xs[0]], [ys[0]], s=80, marker="*", color="#00c000", label="start", zorder=4)
        ax.scatter([xs[-1]], [ys[-1]], s=50, marker="X", color="#e00000", label="end", zorder=4)
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    handles, labels = ax.get_legend_handles_labels()
    handles += [Patch(facecolor="#202020", label="occupied"), Patch(facecolor="#ffffff", edgecolor="#888888",
                label="free"), Patch(facecolor="#c8c8c8", label="unknown")]
    ax.legend(handles=handles, loc="upper right", fontsize=7, framealpha=0.85)


def cmd_map(data_path, out_path):
    with open(data_path) as f:
        d = json.load(f)
    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    draw_map(ax, d)
    ax.set_title(d["title"], fontsize=10)
    save(fig, out_path)


def resample(ts, vs, grid):
    """Value of a step-held series at each grid time; after its end the last value holds."""
    out, k = [], 0
    for t in grid:
        while k + 1 < len(ts) and ts[k + 1] <= t:
            k += 1
        out.append(vs[k] if ts else float("nan"))
    return out


def mean_std(rows):
    n = len(rows)
    means, stds = [], []
    for col in zip(*rows):
        m = sum(col) / n
        means.append(m)
        stds.append(math.sqrt(sum((v - m) ** 2 for v in col) / (n - 1)) if n > 1 else 0.0)
    return means, stds


def moving_average(vs, w):
    out, acc = [], 0.0
    for i, v in enumerate(vs):
        acc += v
        if i >= w:
            acc -= vs[i - w]
        out.append(acc / min(i + 1, w))
    return out


def cmd_report(data_path, fig_dir):
    with open(data_path) as f:
        d = json.load(f)
    os.makedirs(fig_dir, exist_ok=True)
    worlds, policies = d["worlds"], d["policies"]
    runs = d["runs"]
    written = []

    # Energy box plots, ours beside the paper's.
    fig, axes = plt.subplots(1, len(worlds), figsize=(4.8 * len(worlds), 4.6), squeeze=False)
    for wi, w in enumerate(worlds):
        ax = axes[0][wi]
        pos, labels = 0, []
        for pi, p in enumerate(policies):
            e = [r["energy_j"] / 1000.0 for r in runs if r["world"] == w and r["policy"] == p]
            if e:
                b = ax.boxplot([e], positions=[pos], widths=0.6, patch_artist=True)
                for patch in b["boxes"]:
                    patch.set_facecolor(color_of(p, pi))
                    patch.set_alpha(0.8)
                ax.scatter([pos] * len(e), e, s=10, color="black", zorder=3)
                labels.append((pos, f"{p}\n(ours, n={len(e)})"))
                pos += 1
            paper = d.get("paper_boxplot", {}).get(w, {}).get(p)
            if paper:
                stats = [{"med": paper["median"], "q1": paper["lower_quartile"], "q3": paper["upper_quartile"],
                          "whislo": paper["lower_whisker"], "whishi": paper["upper_whisker"], "fliers": []}]
                b = ax.bxp(stats, positions=[pos], widths=0.6, patch_artist=True)
                for patch in b["boxes"]:
                    patch.set_facecolor("white")
                    patch.set_edgecolor(color_of(p, pi))
                    patch.set_hatch("//")
                labels.append((pos, f"{p}\n(paper)"))
                pos += 1
            pos += 0.5
        ax.set_xticks([x for x, _ in labels])
        ax.set_xticklabels([t for _, t in labels], fontsize=7)
        ax.set_ylabel("mission energy (kJ)")
        ax.set_title(f"{w}: total energy per run")
        ax.grid(axis="y", alpha=0.3)
    save(fig, os.path.join(fig_dir, "energy_boxplot.png"))
    written.append("energy_boxplot.png")

    for w in worlds:
        for kind in ("explored", "power"):
            fig, ax = plt.subplots(figsize=(7.0, 4.4))
            for pi, p in enumerate(policies):
                rs = [r for r in runs if r["world"] == w and r["policy"] == p and r["t"]]
                if not rs:
                    continue
                t_end = max(r["t"][-1] for r in rs)
                grid = [0.5 * k for k in range(int(t_end / 0.5) + 1)]
                if kind == "explored":
                    series = [resample(r["t"], [100.0 * v for v in r["explored"]], grid) for r in rs]
                else:
                    # Each run only while it flies, smoothed over 2 s.
                    series = []
                    for r in rs:
                        vals = moving_average(resample(r["t"], r["power_w"], grid), 4)
                        series.append([v if t <= r["t"][-1] else float("nan") for v, t in zip(vals, grid)])
                if kind == "power":
                    means, stds = [], []
                    for col in zip(*series):
                        live = [v for v in col if not math.isnan(v)]
                        if not live:
                            means.append(float("nan"))
                            stds.append(0.0)
                            continue
                        m = sum(live) / len(live)
                        means.append(m)
                        stds.append(math.sqrt(sum((v - m) ** 2 for v in live) / (len(live) - 1))
                                    if len(live) > 1 else 0.0)
                else:
                    means, stds = mean_std(series)
                c = color_of(p, pi)
                ax.plot(grid, means, color=c, label=f"{p} (mean of {len(rs)})")
                ax.fill_between(grid, [m - s for m, s in zip(means, stds)], [m + s for m, s in zip(means, stds)],
                                color=c, alpha=0.2, linewidth=0)
            ax.set_xlabel("mission time (s)")
            if kind == "explored":
                ax.set_ylabel("explored volume (%)")
                ax.set_title(f"{w}: explored over time (mean ± 1σ)")
                ax.set_ylim(0, 100)
            else:
                ax.set_ylabel("electrical power (W, 2 s mean)")
                ax.set_title(f"{w}: power over time (mean ± 1σ over runs still flying)")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
            name = f"{kind}_{w}.png"
            save(fig, os.path.join(fig_dir, name))
            written.append(name)
    print("\n".join(written))


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("map", "report"):
        sys.stderr.write("usage: eaae_plots.py map DATA.json OUT.png | report DATA.json FIGDIR\n")
        return 2
    if sys.argv[1] == "map":
        cmd_map(sys.argv[2], sys.argv[3])
    else:
        cmd_report(sys.argv[2], sys.argv[3])
    return 0


if __name__ == "__main__":
    sys.exit(main())
