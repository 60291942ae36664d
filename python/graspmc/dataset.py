"""Grasp datasets over a folder of meshes and one or more grippers.

For each (object, gripper) pair: demonstrations found in simulation, then the learner's grasps
with their statistics, in one HDF5 file per pair (the layout is below, after ACRONYM's). Pairs
run locally on every core by default (threads: the library releases the GIL), or on a Ray
cluster, one task per pair. Each pair's seeds come from the base seed and the pair's names
alone, so a pair gives the same file whatever worker makes it. A run is resumable: finished
pairs (their file exists) are skipped, a pair whose worker dies is redone (Ray retries the
task), and a file appears only complete: it is written under a temporary name in the output
folder and renamed.

File ``<object>__<gripper>.h5``::

    /grasps/transforms        (G, 4, 4) T_object_gripper, metres (as ACRONYM's grasps/transforms)
    /grasps/poses             (G, 7) x y z qw qx qy qz
    /grasps/qualities/epsilon (G,) Ferrari-Canny ε of each learned grasp
    /grasps/visits            (G,) post-burn-in iterations the chain spent there
    /grasps/first_iteration   (G,) the iteration that first reached it
    /found/transforms, /found/poses, /found/qualities/epsilon: every distinct valid grasp the
        learner evaluated (sketch, burn-in, chain proposals accepted or not), F of them;
    /found/evaluation         (F,) evaluations spent when it was first evaluated (from 1)
    /found/phase              (F,) "sketch", "burn_in" or "sampling"
    /demonstrations/transforms, /demonstrations/poses, /demonstrations/qualities/epsilon,
    /demonstrations/surface_points (D, 3)
    /object   attrs: file, unit_scale, center_of_mass, torque_scale, volume (NaN if open)
    /gripper  attrs: file, spec_toml (the grasp spec in use)
    root attrs: status ("complete", "too_few_demonstrations", "no_demonstration"),
        graspmc_version, settings (JSON), demonstration_seed, learner_seed, sketch_seed,
        statistics (JSON: the learner's and the demonstration search's counts; no timings,
        so that equal work gives equal files)

Command line: ``python -m graspmc.dataset MESHES --gripper URDF [--gripper URDF ...] --out DIR``
(also installed as ``graspmc-dataset``); ``--ray auto`` (or an address, or ``local``) runs on
Ray. ``graspmc-dataset --help`` lists the settings.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import dataclasses
import hashlib
import json
import os
import sys
import uuid
from pathlib import Path
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence

import numpy as np

import graspmc

MESH_SUFFIXES = (".obj", ".stl", ".dae")
PARTIAL_MARK = ".partial-"


@dataclasses.dataclass(frozen=True)
class Settings:
    """What every pair of a dataset is made with (stored in each file)."""

    #: Demonstrations to find per pair.
    demonstrations: int = 5
    #: Post-burn-in learner iterations per pair.
    iterations: int = 1000
    #: The base seed; each pair's seeds derive from it and the pair's names.
    seed: int = 0
    #: The meshes' unit in metres (0.001 for millimetres).
    unit_scale: float = 1.0
    #: Options of the learner (``graspmc.Learner`` keywords; seeds are set per pair).
    learner: Dict[str, Any] = dataclasses.field(default_factory=dict)
    #: Options of the demonstration search (``graspmc.demonstrate`` keywords; not count/seed).
    demonstration: Dict[str, Any] = dataclasses.field(default_factory=dict)
    #: Options of the built-in evaluator (``graspmc.Evaluator.builtin`` keywords).
    evaluator: Dict[str, Any] = dataclasses.field(default_factory=dict)

    def to_json(self) -> str:
        return json.dumps(dataclasses.asdict(self), sort_keys=True)


@dataclasses.dataclass(frozen=True)
class Pair:
    """One (object mesh, gripper URDF) pair and the file it makes."""

    object_path: Path
    gripper_path: Path

    @property
    def file_name(self) -> str:
        return f"{self.object_path.stem}__{self.gripper_path.stem}.h5"


def pair_seeds(settings: Settings, pair: Pair) -> Dict[str, int]:
    """The pair's seeds: from the base seed and the file names only (not the folder, the
    worker or the order), so that a pair is made the same wherever it runs."""
    key = f"{settings.seed}/{pair.object_path.name}/{pair.gripper_path.name}".encode()
    base = int.from_bytes(hashlib.sha256(key).digest()[:8], "little")
    mask = (1 << 64) - 1
    return {
        "demonstration_seed": base,
        "learner_seed": (base + 1) & mask,
        "sketch_seed": (base + 2) & mask,
    }


def find_meshes(folder: Path) -> List[Path]:
    """The mesh files (OBJ, STL, DAE) directly in `folder`, sorted by name."""
    meshes = sorted(p for p in Path(folder).iterdir() if p.is_file() and p.suffix.lower() in MESH_SUFFIXES)
    if not meshes:
        raise FileNotFoundError(f"no mesh (.obj, .stl, .dae) in {folder}")
    return meshes


def pairs_of(meshes: Sequence[Path], grippers: Sequence[Path]) -> List[Pair]:
    """Every (mesh, gripper) pair, object by object; refuses two pairs writing one file."""
    pairs = [Pair(Path(m), Path(g)) for m in meshes for g in grippers]
    names = [p.file_name for p in pairs]
    clashes = sorted({n for n in names if names.count(n) > 1})
    if clashes:
        raise ValueError(f"several pairs would write the same file: {', '.join(clashes)}")
    return pairs


def _without_timings(value: Any) -> Any:
    """Statistics without their timings (which differ from run to run)."""
    if isinstance(value, dict):
        return {k: _without_timings(v) for k, v in value.items() if not k.endswith("_seconds")}
    return value


def _transforms(poses: np.ndarray) -> np.ndarray:
    return np.array([graspmc.pose_to_matrix(p) for p in poses]).reshape(-1, 4, 4)


def _write_poses(group: Any, poses: np.ndarray, qualities: np.ndarray) -> None:
    group.create_dataset("transforms", data=_transforms(poses))
    group.create_dataset("poses", data=poses.reshape(-1, 7))
    group.create_group("qualities").create_dataset("epsilon", data=qualities)


def make_pair(pair: Pair, out_dir: Path, settings: Settings) -> Path:
    """Makes the file of one pair in `out_dir` unless it exists; gives its path.

    Loads the gripper and the object, finds the demonstrations, learns, and writes the file
    under a temporary name that is renamed when complete."""
    import h5py

    out_dir = Path(out_dir)
    final = out_dir / pair.file_name
    if final.exists():
        return final
    seeds = pair_seeds(settings, pair)
    gripper = graspmc.Gripper.load_urdf(pair.gripper_path)
    obj = graspmc.Object.load_mesh(pair.object_path, unit_scale=settings.unit_scale)
    evaluator = graspmc.Evaluator.builtin(gripper, obj, **settings.evaluator)
    demos = graspmc.demonstrate(
        evaluator,
        obj,
        count=settings.demonstrations,
        seed=seeds["demonstration_seed"],
        allow_fewer=True,
        **settings.demonstration,
    )
    statistics: Dict[str, Any] = {"demonstration": _without_timings(demos.stats)}
    if len(demos) == 0:
        status = "no_demonstration"
        grasps = {
            "poses": np.zeros((0, 7)),
            "qualities": np.zeros(0),
            "visits": np.zeros(0, dtype=np.uint64),
            "first_iterations": np.zeros(0, dtype=np.uint64),
        }
        found = {
            "poses": np.zeros((0, 7)),
            "qualities": np.zeros(0),
            "evaluations": np.zeros(0, dtype=np.uint64),
            "phases": [],
        }
    else:
        status = "complete" if demos.outcome == "complete" else "too_few_demonstrations"
        options = dict(settings.learner, seed=seeds["learner_seed"], sketch_seed=seeds["sketch_seed"])
        learner = graspmc.Learner(evaluator, demos.poses, **options)
        learner.run(settings.iterations)
        grasps = learner.grasps()
        found = learner.found()
        statistics["learner"] = _without_timings(learner.stats())

    out_dir.mkdir(parents=True, exist_ok=True)
    partial = out_dir / f".{pair.file_name}{PARTIAL_MARK}{os.getpid()}-{uuid.uuid4().hex}"
    try:
        with h5py.File(partial, "w", track_order=True) as f:
            f.attrs["status"] = status
            f.attrs["graspmc_version"] = graspmc.__version__
            f.attrs["settings"] = settings.to_json()
            for name, value in seeds.items():
                f.attrs[name] = np.uint64(value)
            f.attrs["statistics"] = json.dumps(statistics, sort_keys=True)
            group = f.create_group("grasps")
            _write_poses(group, grasps["poses"], grasps["qualities"])
            group.create_dataset("visits", data=grasps["visits"])
            group.create_dataset("first_iteration", data=grasps["first_iterations"])
            group = f.create_group("found")
            _write_poses(group, found["poses"], found["qualities"])
            group.create_dataset("evaluation", data=found["evaluations"])
            group.create_dataset("phase", data=np.array(found["phases"], dtype="S8"))
            group = f.create_group("demonstrations")
            _write_poses(group, demos.poses, demos.qualities)
            group.create_dataset("surface_points", data=demos.surface_points.reshape(-1, 3))
            group = f.create_group("object")
            group.attrs["file"] = pair.object_path.name
            group.attrs["unit_scale"] = settings.unit_scale
            group.attrs["center_of_mass"] = obj.center_of_mass
            group.attrs["torque_scale"] = obj.torque_scale
            group.attrs["volume"] = np.nan if obj.volume is None else obj.volume
            group = f.create_group("gripper")
            group.attrs["file"] = pair.gripper_path.name
            group.attrs["spec_toml"] = gripper.spec_toml()
        os.replace(partial, final)
    finally:
        if partial.exists():
            partial.unlink()
    return final


def remove_partial_files(out_dir: Path) -> List[Path]:
    """Removes the temporary files of pairs whose worker died; call when none is running."""
    out_dir = Path(out_dir)
    if not out_dir.is_dir():
        return []
    stale = [p for p in out_dir.iterdir() if p.name.startswith(".") and PARTIAL_MARK in p.name]
    for path in stale:
        path.unlink()
    return stale


@dataclasses.dataclass
class RunReport:
    """What a run did."""

    made: List[Path]
    skipped: List[Path]
    failed: Dict[str, str]


def _report_progress(done: int, total: int, name: str, stream=sys.stderr) -> None:
    print(f"[{done}/{total}] {name}", file=stream, flush=True)


def run_local(
    pairs: Sequence[Pair],
    out_dir: Path,
    settings: Settings,
    workers: Optional[int] = None,
    progress: Optional[Callable[[int, int, str], None]] = _report_progress,
) -> RunReport:
    """Makes every pair's file on this machine, `workers` pairs at a time (all cores by
    default), skipping finished pairs."""
    out_dir = Path(out_dir)
    remove_partial_files(out_dir)
    skipped = [out_dir / p.file_name for p in pairs if (out_dir / p.file_name).exists()]
    todo = [p for p in pairs if not (out_dir / p.file_name).exists()]
    report = RunReport(made=[], skipped=skipped, failed={})
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) as pool:
        futures = {pool.submit(make_pair, p, out_dir, settings): p for p in todo}
        for done, future in enumerate(concurrent.futures.as_completed(futures), start=1):
            pair = futures[future]
            try:
                report.made.append(future.result())
            except Exception as error:  # noqa: BLE001 - one pair's failure is reported, the rest go on
                report.failed[pair.file_name] = f"{type(error).__name__}: {error}"
            if progress:
                progress(done, len(todo), pair.file_name)
    return report


def run_ray(
    pairs: Sequence[Pair],
    out_dir: Path,
    settings: Settings,
    address: Optional[str] = None,
    max_retries: int = 3,
    progress: Optional[Callable[[int, int, str], None]] = _report_progress,
) -> RunReport:
    """Makes every pair's file on a Ray cluster, one task per pair, skipping finished pairs.

    `address` is passed to ``ray.init`` ("auto" joins the running cluster, None starts a
    local one) unless Ray is initialised already. A task whose worker dies is retried up to
    `max_retries` times. The output folder must be shared by every node (a network file
    system), as must the meshes and grippers at the same paths."""
    import ray

    if not ray.is_initialized():
        ray.init(address=address, include_dashboard=False, log_to_driver=False)
    out_dir = Path(out_dir).resolve()
    remove_partial_files(out_dir)
    skipped = [out_dir / p.file_name for p in pairs if (out_dir / p.file_name).exists()]
    todo = [p for p in pairs if not (out_dir / p.file_name).exists()]
    task = ray.remote(max_retries=max_retries, retry_exceptions=False)(make_pair)
    pending = {task.remote(p, out_dir, settings): p for p in todo}
    report = RunReport(made=[], skipped=skipped, failed={})
    done = 0
    while pending:
        ready, _ = ray.wait(list(pending), num_returns=1)
        for ref in ready:
            pair = pending.pop(ref)
            done += 1
            try:
                report.made.append(Path(ray.get(ref)))
            except Exception as error:  # noqa: BLE001 - reported per pair
                report.failed[pair.file_name] = f"{type(error).__name__}: {error}"
            if progress:
                progress(done, len(todo), pair.file_name)
    remove_partial_files(out_dir)
    return report


def _option_value(text: str) -> Any:
    """A command-line option value: JSON when it parses (numbers, true, null), else text."""
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def _options(items: Iterable[str], flag: str) -> Dict[str, Any]:
    options = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name:
            raise SystemExit(f"error: {flag} takes NAME=VALUE, not `{item}`")
        options[name] = _option_value(value)
    return options


def main(argv: Optional[Sequence[str]] = None) -> int:
    """The command line (``python -m graspmc.dataset``, ``graspmc-dataset``)."""
    parser = argparse.ArgumentParser(
        prog="graspmc-dataset",
        description="Grasp datasets: for each mesh of a folder and each gripper, demonstrations "
        "and learned grasps in one HDF5 file per pair.",
    )
    parser.add_argument("meshes", type=Path, help="folder of object meshes (.obj, .stl, .dae)")
    parser.add_argument("--gripper", type=Path, action="append", required=True, help="gripper URDF (repeatable)")
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--demonstrations", type=int, default=Settings.demonstrations)
    parser.add_argument("--iterations", type=int, default=Settings.iterations)
    parser.add_argument("--seed", type=int, default=Settings.seed)
    parser.add_argument("--unit-scale", type=float, default=Settings.unit_scale, help="mesh unit in metres")
    parser.add_argument("--learner-option", action="append", default=[], metavar="NAME=VALUE")
    parser.add_argument("--demonstration-option", action="append", default=[], metavar="NAME=VALUE")
    parser.add_argument("--evaluator-option", action="append", default=[], metavar="NAME=VALUE")
    parser.add_argument("--workers", type=int, default=None, help="local pairs at a time (default: all cores)")
    parser.add_argument(
        "--ray",
        metavar="ADDRESS",
        default=None,
        help="run on Ray: `auto` joins the running cluster, `local` starts one here, else a cluster address",
    )
    args = parser.parse_args(argv)
    settings = Settings(
        demonstrations=args.demonstrations,
        iterations=args.iterations,
        seed=args.seed,
        unit_scale=args.unit_scale,
        learner=_options(args.learner_option, "--learner-option"),
        demonstration=_options(args.demonstration_option, "--demonstration-option"),
        evaluator=_options(args.evaluator_option, "--evaluator-option"),
    )
    pairs = pairs_of(find_meshes(args.meshes), args.gripper)
    if args.ray is None:
        report = run_local(pairs, args.out, settings, workers=args.workers)
    else:
        report = run_ray(pairs, args.out, settings, address=None if args.ray == "local" else args.ray)
    print(f"{len(report.made)} made, {len(report.skipped)} already there, {len(report.failed)} failed")
    for name, error in sorted(report.failed.items()):
        print(f"failed: {name}: {error}", file=sys.stderr)
    return 1 if report.failed else 0


if __name__ == "__main__":
    sys.exit(main())
