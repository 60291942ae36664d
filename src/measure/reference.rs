//! Reference grasp sets: the valid grasps of a dense demonstration-style search over the whole
//! surface, found by none of the learners they judge (docs/design.md, "The measures").

use std::fmt::Write as _;
use std::ops::ControlFlow;
use std::path::Path;
use std::time::{Duration, Instant};

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::{Unit, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::MeasureError;
use crate::evaluate::{
    DemonstrationOptions, EvaluationTally, GraspEvaluator, GraspStatus, SurfacePoint, SurfaceSampler,
    candidate_grasps, search_approach_axis,
};
use crate::object::GraspObject;
use crate::pose::Pose;

/// How a reference set is searched: `surface_points` points drawn uniformly by area (seeded),
/// at each the candidate grid of the demonstration search, every candidate evaluated.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceOptions {
    /// Surface points searched.
    pub surface_points: usize,
    /// The grid at each point: its approach directions (`approach_axis`, `max_tilt`,
    /// `tilt_rings`, `ring_directions`), `rolls` and depths (`depth_range`, `depth_steps`).
    /// Its `count`, `min_separation`, `surface_spacing` and `max_surface_points` are not used.
    pub grid: DemonstrationOptions,
    /// Seed of the surface points' draw.
    pub seed: u64,
    /// Threads evaluating the candidates (at least 1); the set does not depend on it.
    pub threads: usize,
}

impl Default for ReferenceOptions {
    /// 10,000 surface points with the demonstration search's default grid (13 directions up
    /// to 40° from the normal, 8 rolls, 5 depths: 520 candidates a point, 5.2 million in all),
    /// seed 0, one thread.
    fn default() -> Self {
        Self {
            surface_points: 10_000,
            grid: DemonstrationOptions::default(),
            seed: 0,
            threads: 1,
        }
    }
}

impl ReferenceOptions {
    /// The settings that make a reference set, as `(name, value)` pairs: what a stored set is
    /// reused for while they hold. `scene` names the gripper, the object and the evaluator
    /// (the caller's words: file names and contents, options).
    pub fn settings(&self, scene: &str, evaluator: &dyn GraspEvaluator) -> Vec<(String, String)> {
        let grid = &self.grid;
        let axis = search_approach_axis(grid, evaluator);
        let depths = grid.depths(evaluator);
        [
            ("scene", scene.to_owned()),
            ("surface_points", self.surface_points.to_string()),
            ("seed", self.seed.to_string()),
            ("approach_axis", format!("{} {} {}", axis.x, axis.y, axis.z)),
            ("max_tilt", grid.max_tilt.to_string()),
            ("tilt_rings", grid.tilt_rings.to_string()),
            ("ring_directions", grid.ring_directions.to_string()),
            ("rolls", grid.rolls.to_string()),
            (
                "depths",
                depths.iter().map(f64::to_string).collect::<Vec<_>>().join(" "),
            ),
        ]
        .into_iter()
        .map(|(name, value)| (name.to_owned(), value))
        .collect()
    }

    fn check(&self) -> Result<(), MeasureError> {
        for (parameter, value) in [("surface_points", self.surface_points), ("threads", self.threads)] {
            if value == 0 {
                return Err(MeasureError::InvalidOption {
                    parameter,
                    reason: "must be at least 1".to_owned(),
                });
            }
        }
        self.grid.check().map_err(|reason| MeasureError::InvalidOption {
            parameter: "grid",
            reason,
        })
    }
}

/// A grasp of a reference set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceGrasp {
    /// The grasp, `T_object_gripper`.
    pub pose: Pose,
    /// Its quality ε.
    pub quality: f64,
}

/// Where the search of a reference set is, given to the progress callback after every surface
/// point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReferenceProgress {
    /// Surface points searched so far.
    pub surface_points_done: usize,
    /// Surface points in all.
    pub surface_points: usize,
    /// Valid grasps found so far.
    pub grasps: usize,
}

/// The valid grasps of a dense search (see [`ReferenceOptions`]), with the settings that made
/// it.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceSet {
    grasps: Vec<ReferenceGrasp>,
    settings: Vec<(String, String)>,
    evaluations: u64,
    elapsed: Duration,
}

/// Surface points a thread searches between two progress reports.
const POINTS_PER_BLOCK: usize = 16;

/// The valid grasps of each point's grid and the evaluations it took, in the points' order,
/// the points shared out over `threads` threads.
fn search_points(
    evaluator: &dyn GraspEvaluator,
    points: &[SurfacePoint],
    axis: &Unit<Vector3<f64>>,
    depths: &[f64],
    grid: &DemonstrationOptions,
    threads: usize,
) -> Result<Vec<(Vec<ReferenceGrasp>, u64)>, MeasureError> {
    let search = |surface: &SurfacePoint| {
        let mut tally = EvaluationTally::default();
        let mut found = Vec::new();
        for pose in candidate_grasps(surface, axis, depths, grid) {
            let evaluation = tally.evaluate(evaluator, &pose).map_err(MeasureError::Evaluate)?;
            if let Some(evaluation) = evaluation
                && evaluation.status == GraspStatus::Valid
            {
                found.push(ReferenceGrasp {
                    pose,
                    quality: evaluation.quality,
                });
            }
        }
        Ok((found, tally.counts.total()))
    };
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<SearchedPoint>>> = Mutex::new((0..points.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..threads.min(points.len()) {
            scope.spawn(|| {
                loop {
                    let index = next.fetch_add(1, Ordering::Relaxed);
                    let Some(surface) = points.get(index) else { break };
                    let result = search(surface);
                    results.lock().unwrap_or_else(|poison| poison.into_inner())[index] = Some(result);
                }
            });
        }
    });
    results
        .into_inner()
        .unwrap_or_else(|poison| poison.into_inner())
        .into_iter()
        .map(|result| result.expect("every point was searched"))
        .collect()
}

/// What the search of one surface point found: its valid grasps and the evaluations it made.
type SearchedPoint = Result<(Vec<ReferenceGrasp>, u64), MeasureError>;

/// The first line of a reference file.
const FILE_TITLE: &str = "# graspmc reference grasp set";
/// The pose and quality columns of a reference file.
const FILE_COLUMNS: &str = "x,y,z,qw,qx,qy,qz,quality";

impl ReferenceSet {
    /// Searches `object` with `evaluator` (see [`ReferenceOptions`]); `scene` is recorded in
    /// its settings ([`ReferenceOptions::settings`]). Reproducible from `options.seed`.
    ///
    /// # Errors
    /// [`MeasureError::InvalidOption`] and [`MeasureError::NoSurface`] before any evaluation,
    /// [`MeasureError::Evaluate`] when the evaluator fails, [`MeasureError::Cancelled`] when
    /// `progress` breaks.
    pub fn build(
        evaluator: &dyn GraspEvaluator,
        object: &GraspObject,
        options: &ReferenceOptions,
        scene: &str,
        mut progress: impl FnMut(&ReferenceProgress) -> ControlFlow<()>,
    ) -> Result<Self, MeasureError> {
        let started = Instant::now();
        options.check()?;
        let sampler = SurfaceSampler::new(object);
        if !(sampler.area() > 0.0 && sampler.area().is_finite()) {
            return Err(MeasureError::NoSurface);
        }
        let axis = search_approach_axis(&options.grid, evaluator);
        let depths = options.grid.depths(evaluator);
        let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
        // The points first, in the order of the seeded draw (a draw on a degenerate triangle
        // has no normal and is drawn again), then their grids, a block of points at a time
        // across the threads, kept in the points' order.
        let mut points = Vec::with_capacity(options.surface_points);
        while points.len() < options.surface_points {
            points.extend(sampler.draw(&mut rng));
        }
        let mut grasps = Vec::new();
        let mut evaluations = 0;
        let block = POINTS_PER_BLOCK * options.threads;
        for (first, chunk) in points.chunks(block).enumerate() {
            let searched = search_points(evaluator, chunk, &axis, &depths, &options.grid, options.threads)?;
            for (offset, (found, spent)) in searched.into_iter().enumerate() {
                grasps.extend(found);
                evaluations += spent;
                let report = ReferenceProgress {
                    surface_points_done: first * block + offset + 1,
                    surface_points: options.surface_points,
                    grasps: grasps.len(),
                };
                if progress(&report).is_break() {
                    return Err(MeasureError::Cancelled);
                }
            }
        }
        Ok(Self {
            grasps,
            settings: options.settings(scene, evaluator),
            evaluations,
            elapsed: started.elapsed(),
        })
    }

    /// The valid grasps found, in the order searched.
    pub fn grasps(&self) -> &[ReferenceGrasp] {
        &self.grasps
    }

    /// Their poses.
    pub fn poses(&self) -> Vec<Pose> {
        self.grasps.iter().map(|grasp| grasp.pose).collect()
    }

    /// The settings that made it ([`ReferenceOptions::settings`]).
    pub fn settings(&self) -> &[(String, String)] {
        &self.settings
    }

    /// The evaluations the search made.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// The time the search took (zero for a set read from a file).
    pub fn elapsed(&self) -> Duration {
        self.elapsed
    }

    /// The set as the text of a reference file: a title, the settings and the evaluations as
    /// `# name = value` lines, then a CSV of the grasps.
    pub fn to_text(&self) -> String {
        let mut text = format!("{FILE_TITLE}\n");
        for (name, value) in &self.settings {
            let _ = writeln!(text, "# {name} = {value}");
        }
        let _ = writeln!(text, "# evaluations = {}", self.evaluations);
        let _ = writeln!(text, "{FILE_COLUMNS}");
        for grasp in &self.grasps {
            let [x, y, z] = grasp.pose.position_array();
            let [w, qx, qy, qz] = grasp.pose.orientation_wxyz();
            let _ = writeln!(text, "{x},{y},{z},{w},{qx},{qy},{qz},{}", grasp.quality);
        }
        text
    }

    /// Writes [`ReferenceSet::to_text`] to `path`.
    ///
    /// # Errors
    /// [`MeasureError::Io`] when the file cannot be written.
    pub fn write(&self, path: &Path) -> Result<(), MeasureError> {
        std::fs::write(path, self.to_text()).map_err(|error| MeasureError::Io {
            path: path.display().to_string(),
            message: error.to_string(),
        })
    }

    /// Reads a reference file that [`ReferenceSet::write`] wrote.
    ///
    /// # Errors
    /// [`MeasureError::Io`] when it cannot be read, [`MeasureError::Malformed`] naming the
    /// line at fault.
    pub fn read(path: &Path) -> Result<Self, MeasureError> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|error| MeasureError::Io {
            path: shown.clone(),
            message: error.to_string(),
        })?;
        Self::from_text(&text, &shown)
    }

    /// Parses the text of a reference file (`path` names it in errors).
    fn from_text(text: &str, path: &str) -> Result<Self, MeasureError> {
        let malformed = |line: usize, reason: String| MeasureError::Malformed {
            path: path.to_owned(),
            line,
            reason,
        };
        let mut lines = text.lines().enumerate().map(|(index, line)| (index + 1, line));
        match lines.next() {
            Some((_, FILE_TITLE)) => {}
            _ => return Err(malformed(1, format!("expected `{FILE_TITLE}`"))),
        }
        let mut settings = Vec::new();
        let mut evaluations = None;
        let mut grasps = Vec::new();
        let mut columns_seen = false;
        for (number, line) in lines {
            if !columns_seen {
                if line == FILE_COLUMNS {
                    columns_seen = true;
                    continue;
                }
                let Some((name, value)) = line.strip_prefix("# ").and_then(|rest| rest.split_once(" = "))
                else {
                    return Err(malformed(
                        number,
                        "expected `# name = value` or the column header".to_owned(),
                    ));
                };
                if name == "evaluations" {
                    evaluations =
                        Some(value.parse().map_err(|_| {
                            malformed(number, format!("evaluations `{value}` is not a count"))
                        })?);
                } else {
                    settings.push((name.to_owned(), value.to_owned()));
                }
                continue;
            }
            let fields: Vec<f64> = line
                .split(',')
                .map(|field| field.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|_| malformed(number, "a field is not a number".to_owned()))?;
            let [x, y, z, w, qx, qy, qz, quality] = fields[..] else {
                return Err(malformed(number, format!("{} fields, not 8", fields.len())));
            };
            let pose = Pose::try_from_arrays([x, y, z], [w, qx, qy, qz])
                .map_err(|error| malformed(number, error.to_string()))?;
            if !(quality.is_finite() && quality > 0.0) {
                return Err(malformed(
                    number,
                    format!("quality {quality} is not a valid grasp's"),
                ));
            }
            grasps.push(ReferenceGrasp { pose, quality });
        }
        if !columns_seen {
            return Err(malformed(
                text.lines().count(),
                format!("no `{FILE_COLUMNS}` header"),
            ));
        }
        Ok(Self {
            grasps,
            settings,
            evaluations: evaluations
                .ok_or_else(|| malformed(text.lines().count(), "no `# evaluations = N` line".to_owned()))?,
            elapsed: Duration::ZERO,
        })
    }

    /// The set stored at `path` when it was made with the settings `options` and `scene` give
    /// for `evaluator`; `None` when there is no file or its settings differ.
    ///
    /// # Errors
    /// As [`ReferenceSet::read`], for a file that exists.
    pub fn read_if_current(
        path: &Path,
        options: &ReferenceOptions,
        scene: &str,
        evaluator: &dyn GraspEvaluator,
    ) -> Result<Option<Self>, MeasureError> {
        if !path.exists() {
            return Ok(None);
        }
        let stored = Self::read(path)?;
        Ok((stored.settings == options.settings(scene, evaluator)).then_some(stored))
    }
}
