"""The Python layer over the Rust core: poses, grippers, objects, evaluators, demonstrations,
the learner, GWS quality and the generic sampler, with the bad-input cases."""

import math
import threading

import numpy as np
import pytest

import graspmc

IDENTITY = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]


def quarter_turn_about_z(x=0.0, y=0.0, z=0.0):
    half = math.sqrt(0.5)
    return [x, y, z, half, 0.0, 0.0, half]


# --- poses -------------------------------------------------------------------------------


def test_pose_compose_applies_inner_then_outer():
    outer = quarter_turn_about_z(1.0, 0.0, 0.0)
    inner = [1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
    composed = graspmc.pose_compose(outer, inner)
    # The inner offset along x is turned onto y, then moved by the outer position.
    np.testing.assert_allclose(composed[:3], [1.0, 1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(graspmc.pose_transform_point(outer, [1.0, 0.0, 0.0]), [1.0, 1.0, 0.0], atol=1e-12)


def test_pose_inverse_matrix_and_dual_quaternion_round_trip():
    pose = np.array([0.1, -0.2, 0.3, 0.5, 0.5, -0.5, 0.5])
    np.testing.assert_allclose(graspmc.pose_compose(pose, graspmc.pose_inverse(pose)), IDENTITY, atol=1e-12)
    matrix = graspmc.pose_to_matrix(pose)
    assert matrix.shape == (4, 4)
    np.testing.assert_allclose(matrix[3], [0, 0, 0, 1])
    np.testing.assert_allclose(graspmc.pose_from_matrix(matrix), pose, atol=1e-12)
    dual = graspmc.pose_to_dual_quaternion(pose)
    assert dual.shape == (8,)
    np.testing.assert_allclose(graspmc.pose_from_dual_quaternion(dual), pose, atol=1e-12)


def test_pose_bad_input_is_refused_by_name():
    with pytest.raises(graspmc.InvalidArgument, match="unit quaternion"):
        graspmc.pose_inverse([0, 0, 0, 2, 0, 0, 0])
    with pytest.raises(ValueError, match=r"argument `pose` must have shape \(7,\)"):
        graspmc.pose_inverse([0, 0, 0, 1])
    with pytest.raises(ValueError, match="NaN at row 0, column 0"):
        graspmc.pose_inverse([math.nan, 0, 0, 1, 0, 0, 0])
    with pytest.raises(TypeError, match="real numbers"):
        graspmc.pose_inverse(["a"] * 7)
    with pytest.raises(ValueError, match=r"\(4, 4\)"):
        graspmc.pose_from_matrix(np.eye(3))


# --- grippers and objects ---------------------------------------------------------------


def test_real_gripper_loads_with_an_inferred_spec(franka):
    assert len(franka.finger_names) == 2
    np.testing.assert_allclose(np.linalg.norm(franka.approach_axis), 1.0)
    assert franka.spec_toml().count("[[finger]]") == 2


def test_gripper_spec_file_round_trips(tmp_path, franka):
    from conftest import shared_data

    spec = tmp_path / "franka.toml"
    spec.write_text(franka.spec_toml())
    again = graspmc.Gripper.load_urdf(shared_data() / "grippers/franka_hand/franka_hand.urdf", spec=spec)
    assert again.spec_toml() == franka.spec_toml()


def test_missing_urdf_is_a_library_error_naming_the_file(tmp_path):
    with pytest.raises(graspmc.GraspmcError, match="nothing.urdf"):
        graspmc.Gripper.load_urdf(tmp_path / "nothing.urdf")


def test_real_mesh_loads_with_its_mass_properties(pitcher):
    assert pitcher.vertices.shape[1] == 3 and pitcher.triangles.shape[1] == 3
    assert pitcher.triangles.dtype == np.uint32
    assert 0.05 < pitcher.torque_scale < 0.3
    assert pitcher.center_of_mass.shape == (3,)


def cube(side=0.05):
    h = side / 2
    vertices = np.array([[x, y, z] for x in (-h, h) for y in (-h, h) for z in (-h, h)])
    triangles = np.array(
        [
            [0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
            [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3],
        ]
    )
    return vertices, triangles


def test_object_from_triangles_is_the_closed_cube():
    vertices, triangles = cube()
    box = graspmc.Object.from_triangles(vertices, triangles)
    assert box.volume == pytest.approx(0.05**3, rel=1e-9)
    np.testing.assert_allclose(box.center_of_mass, 0.0, atol=1e-12)
    assert box.warnings == []
    # Millimetres: the same cube.
    in_mm = graspmc.Object.from_triangles(vertices * 1000, triangles, unit_scale=0.001)
    assert in_mm.volume == pytest.approx(box.volume, rel=1e-9)


def test_object_from_triangles_refuses_bad_arrays():
    vertices, triangles = cube()
    with pytest.raises(ValueError, match=r"`vertices` must have shape \(N, 3\)"):
        graspmc.Object.from_triangles(vertices[:, :2], triangles)
    with pytest.raises(TypeError, match="`triangles` must hold integers"):
        graspmc.Object.from_triangles(vertices, triangles.astype(float))
    with pytest.raises(ValueError, match="refers to vertex 8"):
        graspmc.Object.from_triangles(vertices, np.where(triangles == 7, 8, triangles))
    bad = vertices.copy()
    bad[3, 1] = math.nan
    with pytest.raises(ValueError, match="row 3, column 1"):
        graspmc.Object.from_triangles(bad, triangles)


# --- evaluators --------------------------------------------------------------------------


def test_builtin_evaluator_on_demonstrations_of_a_real_gripper(franka_on_pitcher, pitcher, pitcher_demonstrations):
    demos = pitcher_demonstrations
    assert demos.outcome == "complete" and len(demos) == 3
    assert demos.poses.shape == (3, 7) and demos.surface_points.shape == (3, 3)
    results = franka_on_pitcher.evaluate(demos.poses)
    assert len(results) == 3
    assert list(results.statuses) == [0, 0, 0]
    # The poses come back bit for bit, so ε is the demonstration's.
    np.testing.assert_array_equal(results.epsilons, demos.qualities)
    assert results.contacts.shape == (results.contact_counts.sum(), 6)
    assert results.joint_values.shape[0] == 3
    single = franka_on_pitcher.evaluate(demos.poses[0])
    assert single.status == "valid" and single.epsilon == results.epsilons[0]
    np.testing.assert_array_equal(single.contacts, results.contacts[: results.contact_counts[0]])
    # ε of the contacts it reports is the evaluation's ε.
    quality = graspmc.gws_quality(single.contacts, torque_reference=pitcher.center_of_mass, torque_scale=pitcher.torque_scale)
    assert quality["epsilon"] == pytest.approx(single.epsilon, rel=1e-9)


def test_statuses_name_collisions_far_and_near(franka_on_pitcher):
    inside = np.array(IDENTITY)
    far = np.array([5.0, 0, 0, 1, 0, 0, 0])
    results = franka_on_pitcher.evaluate(np.stack([inside, far]))
    names = [graspmc.STATUS_NAMES[code] for code in results.statuses]
    assert names[0] == "collision"
    assert names[1] == "no_contact"
    np.testing.assert_array_equal(results.epsilons, [0.0, 0.0])


def test_evaluate_refuses_bad_shapes_dtypes_and_nan(franka_on_pitcher):
    with pytest.raises(ValueError, match=r"\(7,\) or \(N, 7\), not \(3, 5\)"):
        franka_on_pitcher.evaluate(np.zeros((3, 5)))
    with pytest.raises(TypeError, match="dtype complex128"):
        franka_on_pitcher.evaluate(np.zeros(7, dtype=complex))
    poses = np.tile(IDENTITY, (3, 1))
    poses[2, 4] = math.nan
    with pytest.raises(ValueError, match="row 2, column 4"):
        franka_on_pitcher.evaluate(poses)
    with pytest.raises(graspmc.InvalidArgument, match=r"poses\[1\].*unit quaternion"):
        franka_on_pitcher.evaluate([IDENTITY, [0, 0, 0, 0, 0, 0, 0]])


def test_builtin_options_are_checked_by_the_library(franka, pitcher):
    with pytest.raises(graspmc.InvalidArgument, match="contact_prediction"):
        graspmc.Evaluator.builtin(franka, pitcher, contact_prediction=-1.0)
    with pytest.raises(TypeError, match="unknown evaluator option `frictoin`"):
        graspmc.Evaluator.builtin(franka, pitcher, frictoin=0.3)
    with pytest.raises(ValueError, match="`fast` or `hull`"):
        graspmc.Evaluator.builtin(franka, pitcher, gws_method="exact")


def box_contacts(half=0.025):
    """Two contacts on each of three pairs of opposite faces of a cube: force closure."""
    rows = []
    for axis in range(3):
        for sign in (1.0, -1.0):
            point = np.zeros(3)
            point[axis] = sign * half
            normal = -point / half
            for offset in (-0.01, 0.01):
                shifted = point.copy()
                shifted[(axis + 1) % 3] += offset
                rows.append(np.concatenate([shifted, normal]))
    return np.array(rows)


def test_gws_quality_of_a_contact_set():
    contacts = box_contacts()
    fast = graspmc.gws_quality(contacts, torque_scale=0.05)
    hull = graspmc.gws_quality(contacts, torque_scale=0.05, gws_method="hull")
    assert fast["force_closure"] and fast["rank"] == 6 and fast["epsilon"] > 0
    assert hull["epsilon"] == pytest.approx(fast["epsilon"], rel=1e-9)
    assert hull["facet_count"] > 0 and hull["volume"] > 0 and fast["volume"] is None
    assert graspmc.gws_quality(contacts[:2], torque_scale=0.05)["epsilon"] == 0.0
    assert graspmc.gws_quality(np.zeros((0, 6)))["epsilon"] == 0.0
    tilted = contacts.copy()
    tilted[0, 3:] *= 2.0
    with pytest.raises(graspmc.InvalidArgument, match="normal has length 2"):
        graspmc.gws_quality(tilted, torque_scale=0.05)
    with pytest.raises(ValueError, match=r"\(N, 6\)"):
        graspmc.gws_quality(contacts[:, :5])


def test_contact_callback_evaluator_scores_the_callbacks_contacts():
    vertices, triangles = cube()
    box = graspmc.Object.from_triangles(vertices, triangles)
    seen = []

    def contacts_of(pose):
        seen.append(pose.copy())
        return box_contacts() if pose[0] == 0.0 else []

    evaluator = graspmc.Evaluator.from_contacts(contacts_of, box)
    results = evaluator.evaluate([IDENTITY, [1.0, 0, 0, 1, 0, 0, 0]])
    assert [graspmc.STATUS_NAMES[s] for s in results.statuses] == ["valid", "no_contact"]
    expected = graspmc.gws_quality(box_contacts(), torque_reference=box.center_of_mass, torque_scale=box.torque_scale)
    assert results.epsilons[0] == pytest.approx(expected["epsilon"], rel=1e-12)
    np.testing.assert_array_equal(seen[1], [1.0, 0, 0, 1, 0, 0, 0])


def test_contact_callback_bad_contacts_are_errors_not_verdicts():
    evaluator = graspmc.Evaluator.from_contacts(lambda pose: np.full((8, 6), math.nan), torque_scale=0.05)
    with pytest.raises(ValueError, match="finite"):
        evaluator.evaluate(IDENTITY)
    with pytest.raises(ValueError, match=r"\(N, 6\)"):
        graspmc.Evaluator.from_contacts(lambda pose: np.zeros((8, 3)), torque_scale=0.05).evaluate(IDENTITY)


def test_quality_callback_evaluator_and_its_refusals():
    evaluator = graspmc.Evaluator.from_quality(lambda pose: max(0.0, 0.1 - abs(pose[0])))
    results = evaluator.evaluate([IDENTITY, [0.5, 0, 0, 1, 0, 0, 0]])
    assert list(results.statuses) == [0, 3]
    assert results.epsilons[0] == pytest.approx(0.1)
    assert results.joint_values.shape == (2, 0)
    with pytest.raises(graspmc.GraspmcError, match="must be finite and non-negative"):
        graspmc.Evaluator.from_quality(lambda pose: -1.0).evaluate(IDENTITY)
    with pytest.raises(graspmc.GraspmcError, match="poses\\[0\\]"):
        graspmc.Evaluator.from_quality(lambda pose: math.nan).evaluate([IDENTITY])


class Boom(Exception):
    pass


def raise_boom(*args, **kwargs):
    raise Boom("from the callback")


def test_an_exception_in_a_callback_comes_back_out_of_the_call():
    with pytest.raises(Boom, match="from the callback"):
        graspmc.Evaluator.from_quality(raise_boom).evaluate(IDENTITY)
    with pytest.raises(Boom):
        graspmc.Evaluator.from_contacts(raise_boom, torque_scale=0.05).evaluate([IDENTITY, IDENTITY])
    # A callback returning something that is not a number raises its TypeError.
    with pytest.raises(TypeError):
        graspmc.Evaluator.from_quality(lambda pose: "high").evaluate(IDENTITY)
    # The exception does not linger: the next call is fine.
    assert graspmc.Evaluator.from_quality(lambda pose: 0.5).evaluate(IDENTITY).epsilon == 0.5


# --- demonstrations and the learner -----------------------------------------------------


def test_demonstrate_is_deterministic_and_reports_progress(franka_on_pitcher, pitcher, pitcher_demonstrations):
    reports = []
    again = graspmc.demonstrate(franka_on_pitcher, pitcher, count=3, seed=7, progress=lambda **r: reports.append(r))
    np.testing.assert_array_equal(again.poses, pitcher_demonstrations.poses)
    assert reports[-1]["evaluations"] == again.stats["evaluations"]["total"]
    found = [report["found"] for report in reports]
    assert found == sorted(found) and found[-1] >= 2
    other = graspmc.demonstrate(franka_on_pitcher, pitcher, count=3, seed=8)
    assert not np.array_equal(other.poses, again.poses)


def test_demonstrate_cancel_too_few_and_raising_progress(franka_on_pitcher, pitcher):
    cancelled = graspmc.demonstrate(franka_on_pitcher, pitcher, count=3, progress=lambda **r: r["evaluations"] >= 10)
    assert cancelled.outcome == "cancelled" and cancelled.stats["evaluations"]["total"] == 10
    with pytest.raises(graspmc.GraspmcError, match="found"):
        graspmc.demonstrate(franka_on_pitcher, pitcher, count=3, max_surface_points=1)
    fewer = graspmc.demonstrate(franka_on_pitcher, pitcher, count=3, max_surface_points=1, allow_fewer=True)
    assert fewer.outcome == "too_few" and len(fewer) < 3
    with pytest.raises(Boom):
        graspmc.demonstrate(franka_on_pitcher, pitcher, count=3, progress=raise_boom)
    with pytest.raises(graspmc.InvalidArgument, match="surface_spacing"):
        graspmc.demonstrate(franka_on_pitcher, pitcher, surface_spacing=0.0)


def small_learner(evaluator, demonstrations, **options):
    settings = dict(seed=11, sketch_size=200, burn_in=30)
    settings.update(options)
    return graspmc.Learner(evaluator, demonstrations.poses, **settings)


def test_learner_learns_valid_grasps_deterministically(franka_on_pitcher, pitcher_demonstrations):
    first = small_learner(franka_on_pitcher, pitcher_demonstrations)
    assert first.run(150) == "completed"
    grasps = first.grasps()
    assert grasps["poses"].shape[1] == 7 and len(grasps["qualities"]) >= 1
    assert (grasps["qualities"] > 0).all()
    # Every learned grasp is valid for the evaluator, with the ε the learner recorded.
    checked = franka_on_pitcher.evaluate(grasps["poses"])
    np.testing.assert_array_equal(checked.statuses, 0)
    np.testing.assert_array_equal(checked.epsilons, grasps["qualities"])
    stats = first.stats()
    assert stats["distinct_grasps"] == len(grasps["qualities"])
    assert stats["sampling"]["iterations"] == 150 and stats["burn_in"]["iterations"] == 30
    assert first.chain()["poses"].shape == (150, 7)
    # Every valid grasp evaluated, the chain's among them, each valid with its recorded ε,
    # found in order within the evaluations spent.
    found = first.found()
    assert len(found["qualities"]) == stats["found_grasps"] >= len(grasps["qualities"])
    assert set(found["phases"]) <= {"sketch", "burn_in", "sampling"} and "sampling" in found["phases"]
    assert (np.diff(found["evaluations"].astype(np.int64)) >= 0).all()
    assert 1 <= found["evaluations"][0] and found["evaluations"][-1] <= stats["evaluations_spent"]
    checked = franka_on_pitcher.evaluate(found["poses"])
    np.testing.assert_array_equal(checked.statuses, 0)
    np.testing.assert_array_equal(checked.epsilons, found["qualities"])
    # Runs continue the chain: 100 + 50 iterations give the chain of 150.
    second = small_learner(franka_on_pitcher, pitcher_demonstrations)
    second.run(100)
    second.run(50)
    np.testing.assert_array_equal(second.chain()["poses"], first.chain()["poses"])
    other_seed = small_learner(franka_on_pitcher, pitcher_demonstrations, seed=12)
    other_seed.run(150)
    assert not np.array_equal(other_seed.chain()["poses"], first.chain()["poses"])


def test_default_learner_explores_beside_unchanged_chains(franka_on_pitcher, pitcher_demonstrations):
    poses = pitcher_demonstrations.poses
    explorer = graspmc.Learner(franka_on_pitcher, poses, algorithm="default", seed=5)
    assert explorer.run(40) == "completed"
    stats = explorer.stats()
    found = explorer.found()
    assert stats["sketch_evaluations"]["total"] == 0 and len(found["qualities"]) == stats["found_grasps"]
    assert "exploration" in set(found["phases"]) and stats["found_grasps"] > stats["distinct_grasps"]
    # Every find is valid for the evaluator with the ε the learner recorded.
    checked = franka_on_pitcher.evaluate(found["poses"])
    np.testing.assert_array_equal(checked.statuses, 0)
    np.testing.assert_array_equal(checked.epsilons, found["qualities"])
    # The exploration changes no chain.
    chains_alone = graspmc.Learner(franka_on_pitcher, poses, algorithm="default", seed=5, exploration_proposals=0)
    chains_alone.run(40)
    np.testing.assert_array_equal(chains_alone.chain()["poses"], explorer.chain()["poses"])
    assert set(chains_alone.found()["phases"]) <= {"burn_in", "sampling"}


def test_learner_progress_cancels_and_exceptions_come_out(franka_on_pitcher, pitcher_demonstrations):
    learner = small_learner(franka_on_pitcher, pitcher_demonstrations, algorithm="random_walk")
    reports = []

    def stop_at_20(**report):
        reports.append(report)
        return report["samples_done"] >= 20

    assert learner.run(100, progress=stop_at_20) == "cancelled"
    assert reports[-1]["samples_done"] == 20 and len(learner.chain()["poses"]) == 20
    with pytest.raises(Boom):
        learner.run(10, progress=raise_boom)
    # The chain so far stands and goes on.
    assert learner.run(5) == "completed"


def test_learner_over_a_raising_quality_callback_raises_it(franka_on_pitcher, pitcher_demonstrations):
    calls = []

    def quality(pose):
        calls.append(1)
        if len(calls) > 40:
            raise Boom("evaluation 41")
        return franka_on_pitcher.evaluate(pose).epsilon

    evaluator = graspmc.Evaluator.from_quality(quality)
    learner = graspmc.Learner(evaluator, pitcher_demonstrations.poses, algorithm="random_walk", burn_in=10)
    with pytest.raises(Boom, match="evaluation 41"):
        learner.run(100)


def test_learner_refuses_bad_options_and_demonstrations(franka_on_pitcher, pitcher_demonstrations):
    poses = pitcher_demonstrations.poses
    with pytest.raises(TypeError, match="unknown learner option `iterations`"):
        graspmc.Learner(franka_on_pitcher, poses, iterations=10)
    with pytest.raises(graspmc.InvalidArgument, match="dart_probability"):
        graspmc.Learner(franka_on_pitcher, poses, dart_probability=1.5)
    with pytest.raises(ValueError, match="`kameleon`, `random_walk` or `default`"):
        graspmc.Learner(franka_on_pitcher, poses, algorithm="gibbs")
    with pytest.raises(ValueError, match="`best` or `each_valid_demonstration`"):
        graspmc.Learner(franka_on_pitcher, poses, algorithm="default", chains="all")
    with pytest.raises(graspmc.InvalidArgument, match="exploration_tournament"):
        graspmc.Learner(franka_on_pitcher, poses, algorithm="default", exploration_tournament=0)
    with pytest.raises(graspmc.InvalidArgument, match="exploration_candidates"):
        graspmc.Learner(franka_on_pitcher, poses, algorithm="default", exploration_candidates=0)
    with pytest.raises(graspmc.InvalidArgument, match="exploration_relative_probability"):
        graspmc.Learner(franka_on_pitcher, poses, algorithm="default", exploration_relative_probability=-0.1)
    with pytest.raises(TypeError, match="learner option `burn_in`"):
        graspmc.Learner(franka_on_pitcher, poses, burn_in="many")
    with pytest.raises(graspmc.GraspmcError, match="demonstration"):
        graspmc.Learner(franka_on_pitcher, [IDENTITY])
    with pytest.raises(ValueError, match=r"\(N, 6, 6\)"):
        graspmc.Learner(franka_on_pitcher, poses, region_covariances=np.eye(6))


def test_threads_share_an_evaluator_and_learn_in_parallel(franka_on_pitcher, pitcher_demonstrations):
    """Learners on threads (the GIL released) give the chains they give alone."""
    alone = []
    for seed in (1, 2):
        learner = small_learner(franka_on_pitcher, pitcher_demonstrations, seed=seed)
        learner.run(60)
        alone.append(learner.chain()["poses"])
    together = [None, None]

    def learn(index):
        learner = small_learner(franka_on_pitcher, pitcher_demonstrations, seed=index + 1)
        learner.run(60)
        together[index] = learner.chain()["poses"]

    threads = [threading.Thread(target=learn, args=(i,)) for i in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    for a, b in zip(alone, together):
        np.testing.assert_array_equal(a, b)


def test_a_long_call_releases_the_gil(franka_on_pitcher, pitcher_demonstrations):
    """With a switch interval of minutes, the main thread runs during another thread's call
    only if that call released the GIL."""
    import sys

    rng = np.random.default_rng(0)
    poses = np.repeat(pitcher_demonstrations.poses, 1000, axis=0)
    poses[:, :3] += rng.normal(scale=0.002, size=(len(poses), 3))
    about_to_call, finished = threading.Event(), threading.Event()

    def evaluate_many():
        about_to_call.set()
        franka_on_pitcher.evaluate(poses)
        finished.set()

    interval = sys.getswitchinterval()
    sys.setswitchinterval(300.0)
    try:
        worker = threading.Thread(target=evaluate_many)
        worker.start()
        about_to_call.wait()
        ran_during_the_call = not finished.is_set()
        worker.join()
    finally:
        sys.setswitchinterval(interval)
    assert ran_during_the_call


# --- the generic sampler ----------------------------------------------------------------


def test_sampler_draws_from_a_python_log_density():
    def log_density(x):
        return -0.5 * float(x @ x) / 0.25  # N(0, 0.5² I)

    sampler = graspmc.Sampler(log_density, [1.0, -1.0], seed=3, learn_scale=True, burn_in=500)
    samples = sampler.run(6000)
    assert samples.shape == (6000, 2)
    np.testing.assert_allclose(samples.mean(axis=0), 0.0, atol=0.1)
    np.testing.assert_allclose(samples.std(axis=0), 0.5, rtol=0.15)
    stats = sampler.stats()
    assert stats["iterations"] == 6000 and stats["burn_in_iterations"] == 500
    again = graspmc.Sampler(log_density, [1.0, -1.0], seed=3, learn_scale=True, burn_in=500)
    np.testing.assert_array_equal(again.run(6000), samples)


def test_sampler_support_darting_and_errors():
    # Outside the support (-inf): never visited.
    half_line = graspmc.Sampler(lambda x: 0.0 if x[0] > 0 else -math.inf, [1.0], algorithm="random_walk", seed=1)
    assert (half_line.run(500) > 0).all()
    modes = np.array([[-3.0], [3.0]])
    darting = graspmc.Sampler(
        lambda x: float(np.logaddexp(-0.5 * (x[0] + 3) ** 2 / 0.01, -0.5 * (x[0] - 3) ** 2 / 0.01)),
        [3.0],
        seed=2,
        dart_probability=0.3,
        dart_modes=modes,
        dart_covariances=np.full((2, 1, 1), 0.01),
    )
    samples = darting.run(3000)
    # Without darts the chain would never leave the mode at +3 (60 σ from the other).
    assert 0.1 < (samples < 0).mean() < 0.9
    assert darting.stats()["darts_accepted"] > 0
    with pytest.raises(Boom):
        graspmc.Sampler(raise_boom, [0.0])
    sampler = graspmc.Sampler(lambda x: -float(x @ x), [0.0], seed=1)
    sampler.run(10)
    with pytest.raises(ValueError, match=r"`start` must have shape \(d,\)"):
        graspmc.Sampler(lambda x: 0.0, np.zeros((2, 2)))
    with pytest.raises(ValueError, match="finite"):
        graspmc.Sampler(lambda x: 0.0, [math.nan])
    with pytest.raises(graspmc.GraspmcError, match="NaN|nan"):
        graspmc.Sampler(lambda x: math.nan, [0.0]).run(5)
    with pytest.raises(ValueError, match="dart_modes"):
        graspmc.Sampler(lambda x: 0.0, [0.0], dart_probability=0.5)
    with pytest.raises(graspmc.InvalidArgument, match="noise"):
        graspmc.Sampler(lambda x: 0.0, [0.0], noise=-1.0)
