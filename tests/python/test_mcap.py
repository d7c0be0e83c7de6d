"""read_run on a run folder whose run.mcap stands in for timeline.csv and decisions.json: the
same columns as the CSV (to its printed precision: equal), the same decisions, and a truncated
file named with its byte offset. One short pillars run, shared."""
import json
import os
import shutil
import subprocess

import numpy as np
import pytest

import eaae

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.environ.get("EAAE_CLI", os.path.join(ROOT, "build", "bin", "eaae"))


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("mcap") / "run"
    subprocess.run([CLI, "run", "--world", "pillars", "--seed", "1", "--max-time", "20",
                    "--no-picture", "--out", str(d)], check=True, capture_output=True)
    subprocess.run([CLI, "export", str(d), "--mcap"], check=True, capture_output=True)
    return d


def mcap_only(run_dir, tmp_path):
    d = tmp_path / "mcap_only"
    shutil.copytree(run_dir, d)
    for f in ("timeline.csv", "decisions.json", "voxels.csv"):
        os.remove(d / f)
    return d


def test_read_run_gives_the_timeline_csvs_columns(run_dir, tmp_path):
    csv = eaae.read_run(str(run_dir))
    back = eaae.read_run(str(mcap_only(run_dir, tmp_path)))
    assert list(back["timeline"]) == list(csv["timeline"])
    assert len(csv["timeline"]["t"]) > 150
    for name, column in csv["timeline"].items():
        assert np.array_equal(back["timeline"][name], column), name
    assert back["decisions"] == csv["decisions"]
    assert len(back["decisions"]) == csv["summary"]["decisions"]
    for name in ("x", "y", "z", "t"):
        assert np.array_equal(np.sort(back["voxels"][name]), np.sort(csv["voxels"][name])), name


def test_a_truncated_mcap_names_the_file_and_offset(run_dir, tmp_path):
    d = mcap_only(run_dir, tmp_path)
    data = (d / "run.mcap").read_bytes()
    (d / "run.mcap").write_bytes(data[: len(data) - 1000])
    with pytest.raises(ValueError, match=r"run\.mcap: byte [0-9]+: .*truncated"):
        eaae.read_run(str(d))
