"""graspmc.dataset: the local run (through the command line), resuming, and a local Ray
cluster of 2 worker processes giving the same files, also when a worker is killed mid-run."""

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

import graspmc
from graspmc import dataset
from conftest import shared_data

MESHES = ["019_pitcher_base.obj", "024_bowl.obj", "drake_plate_8in.obj"]
SETTINGS = ["--demonstrations", "2", "--iterations", "100", "--seed", "5"]


@pytest.fixture(scope="module")
def meshes(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("meshes")
    for name in MESHES:
        (folder / name).symlink_to(shared_data() / "objects" / name)
    return folder


@pytest.fixture(scope="module")
def gripper() -> Path:
    return shared_data() / "grippers/franka_hand/franka_hand.urdf"


@pytest.fixture(scope="module")
def local_run(meshes, gripper, tmp_path_factory) -> Path:
    """The dataset made locally by the command line, on every core."""
    out = tmp_path_factory.mktemp("local")
    assert dataset.main([str(meshes), "--gripper", str(gripper), "--out", str(out), *SETTINGS]) == 0
    return out


def file_bytes(folder: Path) -> dict:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_the_graspmc_command_line_makes_the_same_files(local_run, meshes, gripper, tmp_path):
    """`graspmc dataset` (the Rust command line, which runs this package's graspmc.dataset)."""
    binary = os.environ.get("GRASPMC_BIN")
    assert binary, "set GRASPMC_BIN to the graspmc binary (scripts/test-python.sh does)"
    out = tmp_path / "cli"
    args = [binary, "dataset", str(meshes), "--gripper", str(gripper), "--out", str(out), *SETTINGS]
    environment = dict(os.environ, GRASPMC_PYTHON=sys.executable)
    subprocess.run(args, check=True, env=environment)
    assert file_bytes(out) == file_bytes(local_run)
    # Its usage errors are graspmc.dataset's, exit code 2.
    refused = subprocess.run(
        [binary, "dataset", str(meshes), "--gripper", str(gripper), "--out", str(tmp_path / "refused"), "--no-such-flag"],
        env=environment,
        capture_output=True,
        text=True,
    )
    assert refused.returncode == 2 and "--no-such-flag" in refused.stderr


def test_local_run_writes_one_complete_file_per_pair(local_run, meshes, gripper):
    names = sorted(p.name for p in local_run.iterdir())
    assert names == sorted(f"{Path(m).stem}__franka_hand.h5" for m in MESHES)
    evaluator_cache = {}
    for name in names:
        with h5py.File(local_run / name, "r") as f:
            assert f.attrs["status"] == "complete"
            settings = json.loads(f.attrs["settings"])
            assert settings["iterations"] == 100 and settings["demonstrations"] == 2 and settings["seed"] == 5
            poses = f["grasps/poses"][()]
            transforms = f["grasps/transforms"][()]
            epsilon = f["grasps/qualities/epsilon"][()]
            assert len(poses) >= 1 and transforms.shape == (len(poses), 4, 4)
            np.testing.assert_allclose(transforms[0], graspmc.pose_to_matrix(poses[0]))
            assert f["demonstrations/poses"].shape == (2, 7)
            statistics = json.loads(f.attrs["statistics"])
            assert statistics["learner"]["distinct_grasps"] == len(poses)
            assert f["grasps/visits"][()].sum() == 100
            found = f["found/poses"][()]
            assert len(found) == statistics["learner"]["found_grasps"] >= len(poses)
            assert f["found/evaluation"][()][-1] <= statistics["learner"]["evaluations_spent"]
            assert set(f["found/phase"][()]) <= {b"sketch", b"burn_in", b"sampling"}
            mesh = f["object"].attrs["file"]
            assert f["gripper"].attrs["spec_toml"].count("[[finger]]") == 2
        # The learned grasps are valid grasps of the object for the gripper.
        if mesh not in evaluator_cache:
            obj = graspmc.Object.load_mesh(meshes / mesh)
            evaluator_cache[mesh] = graspmc.Evaluator.builtin(graspmc.Gripper.load_urdf(gripper), obj)
        checked = evaluator_cache[mesh].evaluate(poses)
        np.testing.assert_array_equal(checked.statuses, 0)
        # A pose read back from its 7 stored values is bit for bit the chain's state, so its
        # evaluation is the learner's.
        np.testing.assert_array_equal(checked.epsilons, epsilon)


def test_seeds_depend_on_the_pair_alone(meshes, gripper):
    settings = dataset.Settings(seed=5)
    pair = dataset.Pair(meshes / MESHES[0], gripper)
    moved = dataset.Pair(Path("/elsewhere") / MESHES[0], Path("/other") / gripper.name)
    assert dataset.pair_seeds(settings, pair) == dataset.pair_seeds(settings, moved)
    other = dataset.Pair(meshes / MESHES[1], gripper)
    assert dataset.pair_seeds(settings, pair) != dataset.pair_seeds(settings, other)
    assert dataset.pair_seeds(settings, pair) != dataset.pair_seeds(dataset.Settings(seed=6), pair)


def test_a_second_run_skips_finished_pairs_and_removes_partial_files(local_run, meshes, gripper):
    before = file_bytes(local_run)
    stale = local_run / f".{MESHES[0]}__franka_hand.h5{dataset.PARTIAL_MARK}123-dead"
    stale.write_bytes(b"half a file")
    pairs = dataset.pairs_of(dataset.find_meshes(meshes), [gripper])
    report = dataset.run_local(pairs, local_run, dataset.Settings(), progress=None)
    assert report.made == [] and len(report.skipped) == 3 and report.failed == {}
    assert not stale.exists()
    assert file_bytes(local_run) == before


def test_bad_inputs_are_refused(tmp_path, gripper):
    with pytest.raises(FileNotFoundError, match="no mesh"):
        dataset.find_meshes(tmp_path)
    with pytest.raises(SystemExit, match="NAME=VALUE"):
        dataset.main([str(tmp_path), "--gripper", str(gripper), "--out", str(tmp_path), "--learner-option", "seed"])
    with pytest.raises(ValueError, match="same file"):
        dataset.pairs_of([tmp_path / "a.obj", tmp_path / "sub" / "a.obj"], [gripper])
    # A pair that fails (a mesh that is no mesh) is reported; the others are made.
    (tmp_path / "broken.obj").write_text("this is not a mesh\n")
    out = tmp_path / "out"
    report = dataset.run_local(
        dataset.pairs_of([tmp_path / "broken.obj"], [gripper]), out, dataset.Settings(), progress=None
    )
    assert list(report.failed) == ["broken__franka_hand.h5"] and "GraspmcError" in report.failed["broken__franka_hand.h5"]
    assert not out.exists() or list(out.iterdir()) == []


def running_pair_workers():
    """The process ids of Ray workers running a pair now (their title is `ray::make_pair`)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            title = (entry / "cmdline").read_bytes().split(b"\0")[0]
        except OSError:
            continue
        if title.startswith(b"ray::make_pair"):
            found.append(int(entry.name))
    return found


def test_ray_cluster_gives_the_local_files_even_when_a_worker_dies(local_run, meshes, gripper, tmp_path):
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        out = tmp_path / "ray"
        settings = dataset.Settings(demonstrations=2, iterations=100, seed=5)
        pairs = dataset.pairs_of(dataset.find_meshes(meshes), [gripper])
        killed = []

        def kill_one_worker():
            deadline = time.monotonic() + 120
            while not killed and time.monotonic() < deadline:
                for pid in running_pair_workers():
                    os.kill(pid, signal.SIGKILL)
                    killed.append(pid)
                    break
                time.sleep(0.01)

        killer = threading.Thread(target=kill_one_worker)
        killer.start()
        report = dataset.run_ray(pairs, out, settings, progress=None)
        killer.join()
        assert killed, "no worker was seen running a pair"
        assert report.failed == {} and len(report.made) == 3
        assert file_bytes(out) == file_bytes(local_run)
        # Running again: every pair is finished, nothing changes.
        again = dataset.run_ray(pairs, out, settings, progress=None)
        assert again.made == [] and len(again.skipped) == 3
        assert file_bytes(out) == file_bytes(local_run)
    finally:
        ray.shutdown()
