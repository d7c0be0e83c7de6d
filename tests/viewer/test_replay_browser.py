"""The replay page in a real browser (Debian's chromium, headless): it draws the map and the
path without a console error, fetches nothing, and moving the time slider moves the UAV and
grows the map. Run by `make test` with Debian's python3:

    EAAE_CLI=build/bin/eaae /usr/bin/python3 -m pytest tests/viewer
"""
import os
import re
import subprocess
import tempfile

import numpy as np
import pytest
from matplotlib import image

CLI = os.environ.get("EAAE_CLI", "build/bin/eaae")
CHROMIUM = os.environ.get("EAAE_CHROMIUM", "/usr/bin/chromium")
WINDOW = (1200, 800)
# The 3D view's pixels in a WINDOW-sized screenshot: left of the side panel, above the slider.
VIEW = (slice(40, 600), slice(0, 900))


def chromium(page, *args):
    cmd = [CHROMIUM, "--headless=new", "--no-sandbox", "--enable-unsafe-swiftshader",
           "--use-angle=swiftshader", "--enable-logging=stderr", "--v=0",
           f"--window-size={WINDOW[0]},{WINDOW[1]}", "--virtual-time-budget=5000", *args, page]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def run_dir():
    d = tempfile.mkdtemp(prefix="eaae_replay_")
    with open(os.path.join(d, "fixed.yaml"), "w") as f:
        f.write("mission: {decision_latency_s: 0.05}\n")
    r = subprocess.run([CLI, "run", "--world", "pillars", "--seed", "1", "--max-time", "60",
                        "--no-picture", "--view", "--config", os.path.join(d, "fixed.yaml"),
                        "--out", os.path.join(d, "run")], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    return os.path.join(d, "run")


def page_at(run_dir, t):
    return "file://" + os.path.join(run_dir, "replay.html") + f"#t={t}"


def dom_at(run_dir, t):
    r = chromium(page_at(run_dir, t), "--dump-dom")
    assert r.returncode == 0, r.stderr[-2000:]
    return r.stdout, r.stderr


def shot_at(run_dir, t):
    png = os.path.join(run_dir, f"shot_{t}.png")
    r = chromium(page_at(run_dir, t), f"--screenshot={png}")
    assert r.returncode == 0 and os.path.exists(png), r.stderr[-2000:]
    return image.imread(png)[..., :3]


def test_page_fetches_nothing(run_dir):
    text = open(os.path.join(run_dir, "replay.html"), encoding="utf-8").read()
    urls = set(re.findall(r"https?://[^\s\"'<>)]*", text))
    assert {u for u in urls if not u.startswith("http://www.w3.org/")} == set()
    assert "<script src" not in text and "<link" not in text


def test_page_draws_without_console_errors(run_dir):
    dom, log = dom_at(run_dir, 30)
    assert 'data-rendered="1"' in dom
    assert "data-errors" not in dom, re.findall(r'data-errors="[^"]*"', dom)
    console = [line for line in log.splitlines() if "CONSOLE" in line]
    assert not [line for line in console if "rror" in line or "Uncaught" in line], console


def voxels_shown(dom):
    return int(re.search(r"map (\d+) occupied voxels", dom).group(1))


def uav_pixels(img):
    # The UAV and its frustum are the only magenta (#ff33ff) on the page.
    v = img[VIEW]
    mask = (v[..., 0] > 0.85) & (v[..., 1] < 0.45) & (v[..., 2] > 0.85)
    return np.argwhere(mask)


def test_slider_moves_the_uav_and_grows_the_map(run_dir):
    early, late = shot_at(run_dir, 8), shot_at(run_dir, 55)
    for img in (early, late):
        assert img[VIEW].std() > 0.05  # not a blank canvas
    a, b = uav_pixels(early), uav_pixels(late)
    assert len(a) > 20 and len(b) > 20
    assert np.linalg.norm(a.mean(axis=0) - b.mean(axis=0)) > 10  # pixels
    assert np.abs(early[VIEW] - late[VIEW]).mean() > 0.01
    assert voxels_shown(dom_at(run_dir, 55)[0]) > voxels_shown(dom_at(run_dir, 8)[0]) > 0


def test_view_of_a_folder_that_is_no_run_exits_2_naming_the_file():
    d = tempfile.mkdtemp(prefix="eaae_noview_")
    r = subprocess.run([CLI, "view", d], capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and "summary.json" in r.stderr, r.stderr
    assert not os.path.exists(os.path.join(d, "replay.html"))


def fly_simple(prefix, config_text):
    """15 s of `simple`, seed 1, with its replay page, into a new DIR/run: (DIR, the run)."""
    d = tempfile.mkdtemp(prefix=prefix)
    with open(os.path.join(d, "c.yaml"), "w") as f:
        f.write(config_text)
    r = subprocess.run([CLI, "run", "--world", "simple", "--seed", "1", "--max-time", "15",
                        "--no-picture", "--view", "--config", os.path.join(d, "c.yaml"),
                        "--out", os.path.join(d, "run")], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    return d, r


def test_a_windy_run_on_cells_shows_the_wind_and_the_voltage():
    d, _ = fly_simple("eaae_replay_wind_", "mission: {decision_latency_s: 0.05}\n"
                      "plant: {wind_W_mps: [3, 0, 0], cells: {enabled: true}}\n")
    dom, log = dom_at(os.path.join(d, "run"), 10)
    assert 'data-rendered="1"' in dom
    assert "data-errors" not in dom, re.findall(r'data-errors="[^"]*"', dom)
    console = [line for line in log.splitlines() if "CONSOLE" in line]
    assert not [line for line in console if "rror" in line or "Uncaught" in line], console
    assert "wind 3.0 m/s" in dom
    volts = float(re.search(r"voltage (\d+\.\d+) V", dom).group(1))
    assert 13.0 < volts < 16.9  # a 4S pack under a hover's load


def test_a_teams_page_draws_every_uav_and_its_goals():
    d, r = fly_simple("eaae_replay_team_", "mission: {decision_latency_s: 0.05, uavs: 2}\n")
    assert "replay.html" in r.stdout
    dom, log = dom_at(os.path.join(d, "run"), 12)
    assert 'data-rendered="1"' in dom
    assert "data-errors" not in dom, re.findall(r'data-errors="[^"]*"', dom)
    console = [line for line in log.splitlines() if "CONSOLE" in line]
    assert not [line for line in console if "rror" in line or "Uncaught" in line], console
    assert "2 UAVs" in dom and "uav1 (magenta), uav2 (#ffd000)" in dom
    # The teammate in its own colour, #ffd000: full red, which the power ramp (HSL, saturation
    # 0.9, lightness 0.5) never reaches.
    img = shot_at(os.path.join(d, "run"), 12)[VIEW]
    yellow = (img[..., 0] > 0.98) & (np.abs(img[..., 1] - 0.816) < 0.06) & (img[..., 2] < 0.1)
    assert yellow.sum() > 20
