//! The `graspmc` program, run as a user runs it: exit codes and messages of bad arguments and
//! files, and the outputs of each command checked against the library.
//!
//! The tests that demonstrate, learn or run the experiment are slow in a debug build and run
//! in release only (`cargo test --release --test cli -- --include-ignored`).

#[path = "../../tests/contact_support/mod.rs"]
mod contact_support;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Arc;

use graspmc::assets::{object_mesh, parallel_jaw_gripper};
use graspmc::evaluate::{BuiltinEvaluator, BuiltinOptions, GraspEvaluation, GraspEvaluator, GraspStatus};
use graspmc::object::{GraspObject, ObjectOptions};
use graspmc::pose::Pose;

/// Runs `graspmc` with `args`.
fn graspmc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_graspmc"))
        .args(args)
        .output()
        .expect("the graspmc binary runs")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Runs `graspmc` with `args` and fails the test unless it succeeded.
fn graspmc_ok(args: &[&str]) -> String {
    let output = graspmc(args);
    assert!(
        output.status.success(),
        "graspmc {args:?} failed: {}",
        stderr(&output)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// Runs `graspmc` with `args` and fails the test unless it exits with `code` and its standard
/// error names `named`.
fn assert_fails(args: &[&str], code: i32, named: &str) {
    let output = graspmc(args);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(code), "graspmc {args:?}: {message}");
    assert!(
        message.contains(named),
        "graspmc {args:?} should name {named}: {message}"
    );
}

fn path_arg(path: &Path) -> &str {
    path.to_str().expect("temporary paths are UTF-8")
}

/// The library's evaluator of the bundled gripper on the bundled object `name`.
fn library_evaluator(name: &str) -> BuiltinEvaluator {
    let object = GraspObject::from_mesh(object_mesh(name).unwrap(), &ObjectOptions::default()).unwrap();
    BuiltinEvaluator::new(
        Arc::new(parallel_jaw_gripper().unwrap()),
        Arc::new(object),
        BuiltinOptions::default(),
    )
    .unwrap()
}

/// The header and rows of a CSV that graspmc wrote (no quoted fields in these files).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("a header")
        .split(',')
        .map(String::from)
        .collect::<Vec<_>>();
    let rows = lines
        .map(|line| line.split(',').map(String::from).collect::<Vec<_>>())
        .collect::<Vec<_>>();
    assert!(
        rows.iter().all(|r| r.len() == header.len()),
        "{}: ragged rows",
        path.display()
    );
    (header, rows)
}

/// The pose in the first seven fields of a row.
fn row_pose(row: &[String]) -> Pose {
    let v: Vec<f64> = row[..7].iter().map(|f| f.parse().unwrap()).collect();
    Pose::try_from_arrays([v[0], v[1], v[2]], [v[3], v[4], v[5], v[6]]).unwrap()
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

/// The quality written for a pose the program held, against the library's evaluation of the
/// pose read back: reading renormalises the quaternion, which may move its last bits and so ε's.
fn assert_close(written: f64, evaluated: f64) {
    assert!(
        (written - evaluated).abs() <= 1e-9 * evaluated.abs(),
        "written {written}, evaluated {evaluated}"
    );
}

const POSE_HEADER: &str = "x,y,z,qw,qx,qy,qz";

#[test]
fn bad_arguments_exit_with_code_2_and_say_what_is_wrong() {
    let cases: [(&[&str], &str); 5] = [
        (&["frobnicate"], "frobnicate"),
        (&["learn", "--iterations", "many"], "--iterations"),
        (&["learn", "--object", "teapot"], "teapot"),
        (&["evaluate"], "POSES"),
        (&["experiment", "--c-values=0.05,nan"], "--c-values"),
    ];
    for (args, named) in cases {
        assert_fails(args, 2, named);
    }
}

#[test]
fn a_learner_option_out_of_range_is_a_usage_error() {
    let dir = tempfile::tempdir().unwrap();
    let demos = dir.path().join("demos.csv");
    std::fs::write(&demos, format!("{POSE_HEADER}\n0,0,0.3,1,0,0,0\n")).unwrap();
    assert_fails(
        &[
            "learn",
            "--demos",
            path_arg(&demos),
            "--c=-1",
            "--object",
            "plate",
        ],
        2,
        "translation_weight",
    );
}

#[test]
fn a_missing_mesh_file_exits_with_code_1_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("absent.obj");
    for command in ["inspect object", "evaluate poses.csv", "demos"] {
        let mut args: Vec<&str> = command.split(' ').collect();
        args.extend(["--mesh", path_arg(&missing)]);
        let poses = dir.path().join("poses.csv");
        std::fs::write(&poses, format!("{POSE_HEADER}\n0,0,0.3,1,0,0,0\n")).unwrap();
        if args[0] == "evaluate" {
            args[1] = path_arg(&poses);
        }
        assert_fails(&args, 1, path_arg(&missing));
    }
}

#[test]
fn a_bad_pose_row_is_reported_by_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let poses = dir.path().join("poses.csv");
    std::fs::write(
        &poses,
        format!("# grasps\n{POSE_HEADER}\n0,0,0.3,1,0,0,0\n0,0,0.3,0.5,0,0,0\n"),
    )
    .unwrap();
    let output = graspmc(&["evaluate", path_arg(&poses), "--object", "plate"]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    let message = stderr(&output);
    assert!(
        message.contains(&format!("{}: line 4:", poses.display())),
        "{message}"
    );
    assert!(message.contains("unit quaternion"), "{message}");
}

#[test]
fn evaluate_writes_the_verdicts_and_qualities_of_the_library() {
    let dir = tempfile::tempdir().unwrap();
    let poses_path = dir.path().join("poses.csv");
    let out = dir.path().join("out").join("evaluated.csv");
    // Over the plate's rim from above (jaws along y), at its centre, far away, and inside it.
    let poses = [
        "0.12,0,0.03,0,1,0,0",
        "0.12,0,0.035,0,0.7071067811865476,0.7071067811865476,0",
        "0,0,0.1,0,1,0,0",
        "1,1,1,1,0,0,0",
        "0,0,0.002,1,0,0,0",
    ];
    std::fs::write(
        &poses_path,
        format!(
            "{POSE_HEADER},note\n{}\n",
            poses.map(|p| format!("{p},x")).join("\n")
        ),
    )
    .unwrap();
    let summary = graspmc_ok(&[
        "evaluate",
        path_arg(&poses_path),
        "--object",
        "plate",
        "--threads",
        "2",
        "-o",
        path_arg(&out),
    ]);
    assert!(summary.contains("5 poses on plate"), "{summary}");
    let (header, rows) = read_csv(&out);
    assert_eq!(header[..7].join(","), POSE_HEADER);
    assert_eq!(rows.len(), poses.len());
    let evaluator = library_evaluator("plate");
    let names = [
        (GraspStatus::Valid, "valid"),
        (GraspStatus::Collision, "collision"),
        (GraspStatus::NoContact, "no_contact"),
        (GraspStatus::NoForceClosure, "no_force_closure"),
    ];
    for row in &rows {
        let pose = row_pose(row);
        let expected: GraspEvaluation = evaluator.evaluate(&pose).unwrap();
        let status = names.iter().find(|(s, _)| *s == expected.status).unwrap().1;
        assert_eq!(row[column(&header, "status")], status);
        assert_eq!(
            row[column(&header, "quality")].parse::<f64>().unwrap(),
            expected.quality
        );
        assert_eq!(
            row[column(&header, "contacts")],
            expected.contacts.len().to_string()
        );
    }
}

#[test]
fn inspect_describes_the_bundled_gripper_and_objects() {
    let gripper = graspmc_ok(&["inspect", "gripper"]);
    for expected in [
        "left_finger_joint: prismatic",
        "mimics left_finger_joint",
        "frame link `gripper_frame`",
    ] {
        assert!(gripper.contains(expected), "missing {expected:?} in:\n{gripper}");
    }
    let plate = graspmc_ok(&["inspect", "object", "--object", "plate"]);
    let object = library_evaluator("plate").object().clone();
    assert!(
        plate.contains(&format!("{} triangles", object.mesh().triangles().len())),
        "{plate}"
    );
    assert!(plate.contains("watertight: yes"), "{plate}");
    assert!(plate.contains("warnings: none"), "{plate}");
}

/// A real revolute, mimic-coupled gripper with no spec file: `inspect` prints the inferred spec
/// and writes it as TOML, which loads back through `--spec` to the same gripper.
#[test]
fn inspect_writes_the_inferred_spec_of_a_real_gripper_to_edit() {
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/data/grippers/robotiq_2f_85/robotiq_2f_85.urdf");
    assert!(
        urdf.is_file(),
        "the real grippers are needed at {}",
        urdf.display()
    );
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("robotiq.toml");
    let inferred = graspmc_ok(&[
        "inspect",
        "gripper",
        "--gripper",
        path_arg(&urdf),
        "--write-spec",
        path_arg(&spec),
    ]);
    for expected in [
        "frame link `robotiq_arg2f_base_link`, frame origin xyz (0.0000, 0.0000, 0.1303)",
        "left_outer_knuckle: closes finger_joint 0 -> 0.8",
        "right_inner_finger_joint 0 -> -0.8",
        "grasp spec written to",
    ] {
        assert!(
            inferred.contains(expected),
            "missing {expected:?} in:\n{inferred}"
        );
    }
    let text = std::fs::read_to_string(&spec).unwrap();
    assert!(text.starts_with("# Grasp spec of "), "{text}");
    let reloaded = graspmc_ok(&[
        "inspect",
        "gripper",
        "--gripper",
        path_arg(&urdf),
        "--spec",
        path_arg(&spec),
    ]);
    assert_eq!(
        reloaded,
        inferred
            .lines()
            .filter(|line| !line.starts_with("grasp spec written"))
            .map(|l| format!("{l}\n"))
            .collect::<String>()
    );
    let stdout = graspmc_ok(&[
        "inspect",
        "gripper",
        "--gripper",
        path_arg(&urdf),
        "--write-spec",
        "-",
    ]);
    assert_eq!(stdout, text);
}

#[test]
#[cfg_attr(debug_assertions, ignore = "demonstrates and learns: run in release")]
fn demos_then_learn_write_outputs_that_agree_with_the_library() {
    let dir = tempfile::tempdir().unwrap();
    let demos = dir.path().join("demos.csv");
    graspmc_ok(&[
        "demos",
        "--object",
        "plate",
        "--count",
        "3",
        "--seed",
        "4",
        "-o",
        path_arg(&demos),
    ]);
    let evaluator = library_evaluator("plate");
    let (header, rows) = read_csv(&demos);
    assert_eq!(rows.len(), 3);
    for row in &rows {
        let evaluation = evaluator.evaluate(&row_pose(row)).unwrap();
        assert_eq!(evaluation.status, GraspStatus::Valid);
        assert_close(
            row[column(&header, "quality")].parse().unwrap(),
            evaluation.quality,
        );
    }

    let csv = dir.path().join("grasps.csv");
    let json = dir.path().join("grasps.json");
    let learn = |csv: &Path, json: &Path| {
        graspmc_ok(&[
            "learn",
            "--object",
            "plate",
            "--demos",
            path_arg(&demos),
            "--bias",
            "weak",
            "-c",
            "0.05",
            "--iterations",
            "60",
            "--burn-in",
            "20",
            "--seed",
            "9",
            "--csv",
            path_arg(csv),
            "--json",
            path_arg(json),
        ])
    };
    let summary = learn(&csv, &json);
    assert!(summary.contains("distinct valid grasps"), "{summary}");
    let (header, rows) = read_csv(&csv);
    let document: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let stats = &document["stats"];
    assert_eq!(stats["distinct_grasps"].as_u64().unwrap() as usize, rows.len());
    assert_eq!(document["grasps"].as_array().unwrap().len(), rows.len());
    assert_eq!(document["demonstrations"].as_array().unwrap().len(), 3);
    assert_eq!(document["options"]["bias"], "weak");
    assert!(!rows.is_empty(), "the chain starts at a valid demonstration");
    let mut visits = 0;
    for (row, grasp) in rows.iter().zip(document["grasps"].as_array().unwrap()) {
        let pose = row_pose(row);
        assert_eq!(grasp["pose"]["position"][0].as_f64().unwrap(), pose.position().x);
        let evaluation = evaluator.evaluate(&pose).unwrap();
        assert_eq!(evaluation.status, GraspStatus::Valid);
        assert_close(
            row[column(&header, "quality")].parse().unwrap(),
            evaluation.quality,
        );
        visits += row[column(&header, "visits")].parse::<u64>().unwrap();
    }
    assert!(visits <= 60);
    // Every valid grasp evaluated, beside the CSV: the chain's states among them unless they
    // are demonstrations, numbered by the evaluations spent.
    let (found_header, found) = read_csv(&dir.path().join("found.csv"));
    assert_eq!(stats["found_grasps"].as_u64().unwrap() as usize, found.len());
    assert!(
        found.len() > rows.len(),
        "{} found, {} learned",
        found.len(),
        rows.len()
    );
    let spent = stats["evaluations_spent"].as_u64().unwrap();
    for row in &found {
        let evaluation: u64 = row[column(&found_header, "evaluation")].parse().unwrap();
        assert!((1..=spent).contains(&evaluation));
        assert!(["sketch", "burn_in", "sampling"].contains(&row[column(&found_header, "phase")].as_str()));
    }
    assert_eq!(stats["demonstration_evaluations"].as_u64().unwrap(), 6);
    assert!(summary.contains("valid grasps found in"), "{summary}");
    // The same seed gives the same grasps.
    let (csv2, json2) = (dir.path().join("again.csv"), dir.path().join("again.json"));
    learn(&csv2, &json2);
    assert_eq!(std::fs::read(&csv).unwrap(), std::fs::read(&csv2).unwrap());
}

/// `experiment --mesh` studies a mesh file, named by its stem, without the bundled objects.
#[test]
#[cfg_attr(debug_assertions, ignore = "runs a small experiment: run in release")]
fn experiment_studies_a_mesh_file() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("my_plate.obj");
    object_mesh("plate").unwrap().save_obj(&mesh).unwrap();
    let out = dir.path().join("results");
    graspmc_ok(&[
        "experiment",
        "--mesh",
        path_arg(&mesh),
        "--biases",
        "weak",
        "--c-values",
        "0.05",
        "--iterations",
        "30",
        "--rw-runs",
        "1",
        "--out",
        path_arg(&out),
    ]);
    let (header, runs) = read_csv(&out.join("runs.csv"));
    assert_eq!(runs.len(), 2, "one random walk and one Kameleon run");
    assert!(
        runs.iter()
            .all(|run| run[column(&header, "object")] == "my_plate")
    );
    assert!(out.join("grasps-my_plate.png").is_file());
}

#[test]
#[cfg_attr(debug_assertions, ignore = "runs a small experiment: run in release")]
fn experiment_writes_every_output_and_does_not_depend_on_threads() {
    let dir = tempfile::tempdir().unwrap();
    let out: PathBuf = dir.path().join("results");
    let small = [
        "experiment",
        "--objects",
        "plate",
        "--c-values",
        "0.02,0.05",
        "--iterations",
        "50",
        "--rw-runs",
        "2",
    ];
    let printed = graspmc_ok(&[&small[..], &["--threads", "2", "--out", path_arg(&out)]].concat());
    assert!(printed.contains("| random walk (seeds) |"), "{printed}");
    for file in [
        "table.md",
        "table.csv",
        "runs.csv",
        "grasps.csv",
        "demonstrations.csv",
        "dispersion.png",
        "dispersion.svg",
        "grasps-plate.png",
        "grasps-plate.svg",
    ] {
        let length = std::fs::metadata(out.join(file)).map(|m| m.len()).unwrap_or(0);
        assert!(length > 0, "{file} missing or empty");
    }
    let png = std::fs::read(out.join("dispersion.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert!(
        std::fs::read_to_string(out.join("dispersion.svg"))
            .unwrap()
            .contains("<svg")
    );

    let (header, runs) = read_csv(&out.join("runs.csv"));
    assert_eq!(
        runs.len(),
        2 + 3 * 2,
        "two random walks and three biases × two values of c"
    );
    let (table_header, table) = read_csv(&out.join("table.csv"));
    assert_eq!(table.len(), 4);
    // The table's means are those of runs.csv.
    for cell in &table {
        let method = &cell[column(&table_header, "method")];
        let grasps: Vec<f64> = runs
            .iter()
            .filter(|r| &r[column(&header, "method")] == method)
            .map(|r| r[column(&header, "grasps")].parse().unwrap())
            .collect();
        let mean = grasps.iter().sum::<f64>() / grasps.len() as f64;
        let written: f64 = cell[column(&table_header, "mean_grasps")].parse().unwrap();
        assert!((written - mean).abs() < 1e-9, "{method}: {written} vs {mean}");
    }
    // grasps.csv holds every run's grasps.
    let (grasp_header, grasps) = read_csv(&out.join("grasps.csv"));
    let total: usize = runs
        .iter()
        .map(|r| r[column(&header, "grasps")].parse::<usize>().unwrap())
        .sum();
    assert_eq!(grasps.len(), total);
    assert_eq!(grasp_header[..7].join(","), POSE_HEADER);
    let (_, demonstrations) = read_csv(&out.join("demonstrations.csv"));
    assert_eq!(demonstrations.len(), 5);

    // One thread gives the same runs, and the same bytes in every file.
    let single = dir.path().join("single");
    graspmc_ok(&[&small[..], &["--threads", "1", "--out", path_arg(&single)]].concat());
    assert_same_outputs(&out, &single);
    assert!(!header.iter().any(|name| name == "seconds"));

    // --timings adds the measured times.
    let timed = dir.path().join("timed");
    graspmc_ok(&[&small[..], &["--timings", "--out", path_arg(&timed)]].concat());
    let (timed_header, _) = read_csv(&timed.join("runs.csv"));
    assert_eq!(timed_header.last().map(String::as_str), Some("seconds"));
    let table_md = std::fs::read_to_string(timed.join("table.md")).unwrap();
    assert!(table_md.contains("\nwall time "), "{table_md}");
    assert!(
        !std::fs::read_to_string(out.join("table.md"))
            .unwrap()
            .contains("wall time")
    );
}

/// Fails unless folders `a` and `b` hold the same files with the same bytes.
fn assert_same_outputs(a: &Path, b: &Path) {
    let names = |dir: &Path| {
        let mut names: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|entry| entry.unwrap().file_name())
            .collect();
        names.sort();
        names
    };
    assert_eq!(
        names(a),
        names(b),
        "{} and {} hold different files",
        a.display(),
        b.display()
    );
    assert!(!names(a).is_empty());
    for name in names(a) {
        assert!(
            std::fs::read(a.join(&name)).unwrap() == std::fs::read(b.join(&name)).unwrap(),
            "{name:?} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "demonstrates and learns: run in release")]
fn demos_learn_and_evaluate_write_the_same_bytes_for_the_same_seed_whatever_the_threads() {
    let dir = tempfile::tempdir().unwrap();
    let write_all = |out: &Path, threads: &str| {
        std::fs::create_dir(out).unwrap();
        let demos = out.join("demos.csv");
        graspmc_ok(&[
            "demos",
            "--object",
            "plate",
            "--count",
            "2",
            "--seed",
            "4",
            "-o",
            path_arg(&demos),
        ]);
        graspmc_ok(&[
            "learn",
            "--object",
            "plate",
            "--demos",
            path_arg(&demos),
            "--bias",
            "weak",
            "--iterations",
            "30",
            "--burn-in",
            "10",
            "--seed",
            "9",
            "--csv",
            path_arg(&out.join("grasps.csv")),
            "--json",
            path_arg(&out.join("grasps.json")),
        ]);
        graspmc_ok(&[
            "evaluate",
            path_arg(&out.join("grasps.csv")),
            "--object",
            "plate",
            "--threads",
            threads,
            "-o",
            path_arg(&out.join("evaluated.csv")),
        ]);
    };
    let (one, two) = (dir.path().join("one"), dir.path().join("two"));
    write_all(&one, "1");
    write_all(&two, "2");
    assert_same_outputs(&one, &two);
    let (_, evaluated) = read_csv(&one.join("evaluated.csv"));
    assert!(!evaluated.is_empty(), "the learner found grasps to evaluate");
    // --timings adds the measured times to the JSON.
    let json = |path: &Path| std::fs::read_to_string(path).unwrap();
    assert!(!json(&one.join("grasps.json")).contains("_seconds"));
    let timed = dir.path().join("timed.json");
    graspmc_ok(&[
        "learn",
        "--object",
        "plate",
        "--demos",
        path_arg(&one.join("demos.csv")),
        "--iterations",
        "5",
        "--burn-in",
        "5",
        "--timings",
        "--csv",
        path_arg(&dir.path().join("timed.csv")),
        "--json",
        path_arg(&timed),
    ]);
    for field in ["sketch_seconds", "chain_seconds", "evaluating_seconds"] {
        assert!(json(&timed).contains(&format!("\"{field}\"")), "{field}");
    }
}

/// Runs `graspmc` with `args` in the folder `dir` and fails the test unless it succeeded.
fn graspmc_ok_in(dir: &Path, args: &[&str]) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_graspmc"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the graspmc binary runs");
    assert!(
        output.status.success(),
        "graspmc {args:?} failed: {}",
        stderr(&output)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

#[test]
#[cfg_attr(debug_assertions, ignore = "demonstrates and learns: run in release")]
fn the_readme_commands_work() {
    // The README's commands as written (seed 0), and at two seeds where the plate's search
    // used to stop short; tests/demonstrations.rs runs the same search at every seed 0-19.
    for seed in [0u64, 5, 14] {
        let dir = tempfile::tempdir().unwrap();
        let seed_text = seed.to_string();
        // `graspmc learn` with no argument (the seed aside), writing into the working folder.
        let learn: Vec<&str> = if seed == 0 {
            vec!["learn"]
        } else {
            vec!["learn", "--seed", &seed_text]
        };
        let summary = graspmc_ok_in(dir.path(), &learn);
        assert!(
            summary.contains("distinct valid grasps"),
            "seed {seed}: {summary}"
        );
        let (_, grasps) = read_csv(&dir.path().join("grasps.csv"));
        assert!(!grasps.is_empty(), "seed {seed}: no grasps learned");
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.path().join("grasps.json")).unwrap()).unwrap();
        assert_eq!(json["demonstrations"].as_array().unwrap().len(), 5, "seed {seed}");
        // `graspmc demos --object plate --count 5 -o demos.csv`.
        let written = graspmc_ok_in(
            dir.path(),
            &[
                "demos",
                "--object",
                "plate",
                "--count",
                "5",
                "-o",
                "demos.csv",
                "--seed",
                &seed_text,
            ],
        );
        assert!(
            written.starts_with("5 demonstrations of plate"),
            "seed {seed}: {written}"
        );
        let (_, rows) = read_csv(&dir.path().join("demos.csv"));
        assert_eq!(rows.len(), 5, "seed {seed}");
    }
}

#[test]
fn exact_link_meshes_reaches_the_evaluator_of_every_evaluating_command() {
    for command in ["learn", "demos", "experiment", "evaluate"] {
        let help = graspmc_ok(&[command, "--help"]);
        assert!(help.contains("--exact-link-meshes"), "{command}: {help}");
    }
    // `evaluate` with the flag writes the exact-mesh evaluator's verdicts: poses near the
    // bundled pan with the Robotiq 2F-85, whose links are meshes, over its own depth range.
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data");
    assert!(
        data.is_dir(),
        "the real grippers are needed at {}",
        data.display()
    );
    let urdf = data.join("grippers/robotiq_2f_85/robotiq_2f_85.urdf");
    let gripper = Arc::new(
        graspmc::gripper::Gripper::from_urdf_file(&urdf, None, &graspmc::gripper::UrdfOptions::default())
            .unwrap(),
    );
    let object =
        Arc::new(GraspObject::from_mesh(object_mesh("pan").unwrap(), &ObjectOptions::default()).unwrap());
    let depths = graspmc::evaluate::gripper_depth_range(&gripper.approach_reach());
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(8);
    let poses = contact_support::poses_near_surface(&object, &gripper, depths, 40, &mut rng);
    let dir = tempfile::tempdir().unwrap();
    let poses_path = dir.path().join("poses.csv");
    let rows: Vec<String> = poses
        .iter()
        .map(|pose| {
            let [x, y, z] = pose.position_array();
            let [qw, qx, qy, qz] = pose.orientation_wxyz();
            format!("{x:?},{y:?},{z:?},{qw:?},{qx:?},{qy:?},{qz:?}")
        })
        .collect();
    std::fs::write(&poses_path, format!("{POSE_HEADER}\n{}\n", rows.join("\n"))).unwrap();
    let out = dir.path().join("exact.csv");
    graspmc_ok(&[
        "evaluate",
        path_arg(&poses_path),
        "--gripper",
        path_arg(&urdf),
        "--object",
        "pan",
        "--exact-link-meshes",
        "-o",
        path_arg(&out),
    ]);
    let (header, written) = read_csv(&out);
    let exact_options = BuiltinOptions {
        exact_link_meshes: true,
        ..BuiltinOptions::default()
    };
    let exact = BuiltinEvaluator::new(gripper.clone(), object.clone(), exact_options).unwrap();
    let fast = BuiltinEvaluator::new(gripper, object, BuiltinOptions::default()).unwrap();
    let mut differs_from_fast = 0;
    for (row, pose) in written.iter().zip(&poses) {
        let expected = exact.evaluate(pose).unwrap();
        let quality: f64 = row[column(&header, "quality")].parse().unwrap();
        assert_eq!(quality.to_bits(), expected.quality.to_bits(), "{row:?}");
        assert_eq!(
            row[column(&header, "contacts")],
            expected.contacts.len().to_string()
        );
        differs_from_fast += usize::from(fast.evaluate(pose).unwrap() != expected);
    }
    assert_eq!(written.len(), poses.len());
    // The flag matters on these poses: the convex stand-ins give other results on some.
    assert!(
        differs_from_fast > 0,
        "the exact and the fast evaluator agree on every pose"
    );
}

#[test]
#[cfg_attr(debug_assertions, ignore = "searches 26,000 grasps: run in release")]
fn reference_makes_a_set_once_and_reuses_it_while_its_settings_hold() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("reference.csv");
    let make = |points: &str| {
        graspmc_ok(&[
            "reference",
            "--object",
            "pitcher",
            "--surface-points",
            points,
            "--out",
            path_arg(&out),
        ])
    };
    let made = make("50");
    assert!(
        made.contains("made") && made.contains("26000 evaluations"),
        "{made}"
    );
    assert!(made.contains("symmetry order 2"), "{made}");
    let written = std::fs::read_to_string(&out).unwrap();
    assert!(written.starts_with("# graspmc reference grasp set\n"));
    assert!(written.contains("# surface_points = 50\n") && written.contains("# evaluations = 26000\n"));
    let reused = make("50");
    assert!(reused.contains("reused"), "{reused}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), written);
    // Other settings: made again.
    let remade = make("40");
    assert!(
        remade.contains("made") && remade.contains("20800 evaluations"),
        "{remade}"
    );
    assert_fails(
        &["reference", "--surface-points", "0", "--out", path_arg(&out)],
        2,
        "surface-points",
    );
    std::fs::write(&out, "# graspmc reference grasp set\n# nonsense\n").unwrap();
    assert_fails(
        &["reference", "--surface-points", "40", "--out", path_arg(&out)],
        1,
        "line 2",
    );
}

/// `experiment --budget` holds every method to the budget, everything counted, and measures
/// it against a reference set it stores and reuses.
#[test]
#[cfg_attr(debug_assertions, ignore = "runs a small experiment: run in release")]
fn experiment_budget_holds_every_method_to_the_budget() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    let study = |extra: &[&str]| {
        let mut arguments = vec![
            "experiment",
            "--budget",
            "1500",
            "--seeds",
            "2",
            "--reference-points",
            "300",
            "--objects",
            "pitcher",
            "--demo-count",
            "3",
            "--out",
            path_arg(&out),
        ];
        arguments.extend_from_slice(extra);
        graspmc_ok(&arguments)
    };
    let first = study(&[]);
    assert!(first.contains("reference") && first.contains("made"), "{first}");
    let (header, runs) = read_csv(&out.join("budget-runs.csv"));
    assert_eq!(runs.len(), 4 * 2, "four methods, two seeds");
    for run in &runs {
        assert_eq!(run[column(&header, "evaluations")], "1500", "{run:?}");
        let coverage: f64 = run[column(&header, "coverage")].parse().unwrap();
        assert!((0.0..=1.0).contains(&coverage), "{run:?}");
        let regions: usize = run[column(&header, "regions_visited")].parse().unwrap();
        assert!(regions <= 3, "{run:?}");
    }
    let learners_found = runs
        .iter()
        .filter(|run| run[column(&header, "method")] != "random_near_surface")
        .all(|run| run[column(&header, "found_grasps")].parse::<u64>().unwrap() > 0);
    assert!(
        learners_found,
        "the learners start at valid demonstrations and find grasps"
    );
    for file in [
        "budget.md",
        "coverage.png",
        "coverage.svg",
        "reference-pitcher.csv",
    ] {
        assert!(out.join(file).is_file(), "{file}");
    }
    // Run again: the reference is reused, and the same seed gives the same runs.
    let written = std::fs::read(out.join("budget-runs.csv")).unwrap();
    let again = study(&[]);
    assert!(again.contains("reused"), "{again}");
    assert_eq!(std::fs::read(out.join("budget-runs.csv")).unwrap(), written);
    // Some methods only, in any order: the same runs as in the whole study.
    study(&["--methods", "default,random_walk"]);
    let (_, some) = read_csv(&out.join("budget-runs.csv"));
    let expected: Vec<Vec<String>> = runs
        .iter()
        .filter(|run| ["random_walk", "default"].contains(&run[column(&header, "method")].as_str()))
        .cloned()
        .collect();
    assert_eq!(some, expected);
    assert_fails(&["experiment", "--methods", "default"], 2, "budget");
    assert_fails(&["experiment", "--budget", "0"], 2, "budget");
    assert_fails(
        &["experiment", "--budget", "10", "--preset", "paper"],
        2,
        "preset",
    );
}

#[test]
fn dataset_without_a_python_that_has_the_package_says_what_it_needs() {
    // The whole command runs in the Python package's tests (python/tests/test_dataset.py),
    // where the package is installed; here only what a machine without it is told.
    let missing = tempfile::tempdir().unwrap().path().join("no-such-python");
    let output = Command::new(env!("CARGO_BIN_EXE_graspmc"))
        .args(["dataset", "meshes", "--gripper", "hand.urdf", "--out", "out"])
        .env("GRASPMC_PYTHON", &missing)
        .output()
        .expect("the graspmc binary runs");
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{message}");
    assert!(message.contains("no-such-python"), "{message}");
    assert!(message.contains("pip install ."), "{message}");
    assert!(message.contains("GRASPMC_PYTHON"), "{message}");
}
