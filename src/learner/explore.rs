//! The exploration of graspmc's default learner (docs/design.md, "The learner"): a search that
//! grows the set of valid grasps from its frontier, beside the chains and without touching them.

use std::collections::HashMap;
use std::ops::ControlFlow;

use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{LearnerError, WalkSteps};
use crate::pose::Pose;
use crate::sampler::{PoseRandomWalk, SymmetricProposal};

/// How the exploration runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExplorationOptions {
    /// Exploration proposals per iteration of the chains (0: no exploration).
    pub proposals_per_iteration: usize,
    /// The steps of a proposal from its parent (a random-walk step).
    pub steps: WalkSteps,
    /// Two grasps are neighbours when their positions are at most this far apart (metres)...
    pub neighbour_distance: f64,
    /// ...and their orientations at most this angle apart (radians), for some symmetry of the
    /// gripper.
    pub neighbour_angle: f64,
    /// Grasps drawn for each parent choice, the least crowded taken.
    pub tournament: usize,
    /// Candidates drawn for each evaluation, each from a parent of its own: the first that is
    /// neither a known valid grasp's neighbour nor a failed evaluation's is evaluated, else
    /// the last drawn (1: every candidate is evaluated).
    pub candidates: usize,
    /// The probability that a candidate is a relative move, the parent `g` moved as a known
    /// valid grasp `g_j` lies from a neighbour `g_k` of it (`g g_k⁻¹ g_j`), rather than a
    /// random-walk step (in [0, 1]).
    pub relative_probability: f64,
}

impl Default for ExplorationOptions {
    /// None: the paper's learner does not explore.
    fn default() -> Self {
        Self {
            proposals_per_iteration: 0,
            ..DEFAULT_EXPLORATION
        }
    }
}

/// The exploration of graspmc's default learner: 9 proposals per chain iteration, each the
/// first new one of up to 4 candidates, half of them relative moves and half random-walk
/// steps of 6 mm and 0.025 rad; neighbours within 1 cm and 0.25 rad (the coverage
/// tolerances), parents chosen by tournaments of 16; why each (docs/design.md, "The learner").
pub const DEFAULT_EXPLORATION: ExplorationOptions = ExplorationOptions {
    proposals_per_iteration: 9,
    steps: WalkSteps {
        position: 0.006,
        rotation: 0.025,
    },
    neighbour_distance: 0.01,
    neighbour_angle: 0.25,
    tournament: 16,
    candidates: 4,
    relative_probability: 0.5,
};

impl ExplorationOptions {
    pub(crate) fn check(&self) -> Result<(), LearnerError> {
        if self.proposals_per_iteration == 0 {
            return Ok(());
        }
        super::options::positive("exploration_position_step", self.steps.position)?;
        super::options::positive("exploration_rotation_step", self.steps.rotation)?;
        super::options::positive("exploration_neighbour_distance", self.neighbour_distance)?;
        super::options::positive("exploration_neighbour_angle", self.neighbour_angle)?;
        for (parameter, value) in [
            ("exploration_tournament", self.tournament),
            ("exploration_candidates", self.candidates),
        ] {
            if value == 0 {
                return Err(super::options::invalid(parameter, "must be at least 1"));
            }
        }
        if !(0.0..=1.0).contains(&self.relative_probability) {
            return Err(super::options::invalid(
                "exploration_relative_probability",
                format!("must be in [0, 1], not {}", self.relative_probability),
            ));
        }
        Ok(())
    }
}

/// How crowded a valid grasp the exploration may branch from is.
#[derive(Clone, Copy, Debug, Default)]
struct Crowding {
    /// Known valid grasps within the neighbourhood, this one not counted.
    neighbours: u32,
    /// Proposals branched from it.
    children: u32,
}

/// Poses indexed by the cube of side `side` (the neighbour distance) their position lies in,
/// so that a pose's neighbours are looked for in the 27 cubes around it only.
struct PoseGrid {
    side: f64,
    poses: Vec<Pose>,
    cells: HashMap<[i64; 3], Vec<usize>>,
}

impl PoseGrid {
    fn new(side: f64) -> Self {
        Self {
            side,
            poses: Vec::new(),
            cells: HashMap::new(),
        }
    }

    fn cell(&self, position: &Vector3<f64>) -> [i64; 3] {
        position.map(|x| (x / self.side).floor() as i64).into()
    }

    fn insert(&mut self, pose: Pose) {
        let cell = self.cell(pose.position());
        self.cells.entry(cell).or_default().push(self.poses.len());
        self.poses.push(pose);
    }

    /// Calls `visit` with every pose within `side` and `angle` of `pose ∘ S`, for each `S` of
    /// `symmetry` (a pose near several turns of `pose` is visited once per turn), until it
    /// breaks.
    fn visit_neighbours(
        &self,
        pose: &Pose,
        symmetry: &[Pose],
        angle: f64,
        mut visit: impl FnMut(usize) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        for transform in symmetry {
            let seen = pose.compose(transform);
            let [x, y, z] = self.cell(seen.position());
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        let Some(members) = self.cells.get(&[x + dx, y + dy, z + dz]) else {
                            continue;
                        };
                        for &index in members {
                            let other = &self.poses[index];
                            if (other.position() - seen.position()).norm() <= self.side
                                && other.rotation_angle_to(&seen) <= angle
                            {
                                visit(index)?;
                            }
                        }
                    }
                }
            }
        }
        ControlFlow::Continue(())
    }

    /// The poses that are neighbours of `pose`, each once.
    fn neighbours(&self, pose: &Pose, symmetry: &[Pose], angle: f64) -> Vec<usize> {
        let mut found = Vec::new();
        let _ = self.visit_neighbours(pose, symmetry, angle, |index| {
            if !found.contains(&index) {
                found.push(index);
            }
            ControlFlow::Continue(())
        });
        found
    }

    /// Whether some pose is a neighbour of `pose`.
    fn has_neighbour(&self, pose: &Pose, symmetry: &[Pose], angle: f64) -> bool {
        self.visit_neighbours(pose, symmetry, angle, |_| ControlFlow::Break(()))
            .is_break()
    }
}

/// The frontier search: every valid grasp known (the demonstrations, the chains' and its own
/// finds) is a node. A candidate proposal starts from a parent chosen as the least crowded
/// (neighbours plus proposals already made from it) of a few nodes drawn uniformly, and is a
/// random-walk step from it or a relative move (the parent moved as one known grasp lies from
/// a neighbour of it, so along the directions the known set itself spreads in); of a few
/// candidates, the first that is no known grasp's neighbour and no failed evaluation's is
/// evaluated. So the search keeps growing where the known set is thin and spends its
/// evaluations on new ground. It samples no density: its proposals are found grasps, never
/// chain states.
pub(crate) struct Explorer {
    options: ExplorationOptions,
    walk: PoseRandomWalk,
    rng: ChaCha8Rng,
    /// The nodes: the known valid grasps.
    nodes: PoseGrid,
    /// Per node, how crowded it is.
    crowding: Vec<Crowding>,
    /// The evaluated poses that were no valid grasp (kept only with several candidates).
    failures: PoseGrid,
    /// The transforms `S` under which a grasp `g` and `g ∘ S` are the same grasp, the
    /// identity first.
    symmetry: Vec<Pose>,
}

impl Explorer {
    /// An exploration seeded with `seed`, growing from `valid` (valid grasps), for a gripper
    /// whose grasps `g` and `g ∘ S` are the same for every `S` of `symmetry` (the identity
    /// first).
    pub(crate) fn new(
        options: ExplorationOptions,
        seed: u64,
        valid: &[Pose],
        symmetry: Vec<Pose>,
    ) -> Result<Self, LearnerError> {
        let mut explorer = Self {
            options,
            walk: options.steps.walk()?,
            rng: ChaCha8Rng::seed_from_u64(seed),
            nodes: PoseGrid::new(options.neighbour_distance),
            crowding: Vec::new(),
            failures: PoseGrid::new(options.neighbour_distance),
            symmetry,
        };
        for pose in valid {
            explorer.add(*pose);
        }
        Ok(explorer)
    }

    /// Proposals per iteration of the chains.
    pub(crate) fn proposals_per_iteration(&self) -> usize {
        self.options.proposals_per_iteration
    }

    /// The next proposal: the first of up to `candidates` candidates that is on new ground,
    /// else the last.
    pub(crate) fn propose(&mut self) -> Pose {
        let mut candidate = self.candidate();
        for _ in 1..self.options.candidates {
            if self.is_new(&candidate) {
                break;
            }
            candidate = self.candidate();
        }
        candidate
    }

    /// Whether `pose` is neither a node's neighbour nor a failure's.
    fn is_new(&self, pose: &Pose) -> bool {
        let angle = self.options.neighbour_angle;
        !self.nodes.has_neighbour(pose, &self.symmetry, angle)
            && !self.failures.has_neighbour(pose, &self.symmetry, angle)
    }

    /// A candidate from the least crowded of a tournament of nodes: a relative move with
    /// probability `relative_probability` (when the node drawn for it has a neighbour), else a
    /// random-walk step.
    fn candidate(&mut self) -> Pose {
        let count = self.crowding.len();
        let mut parent = self.rng.random_range(0..count);
        for _ in 1..self.options.tournament {
            let other = self.rng.random_range(0..count);
            if self.crowded(other) < self.crowded(parent) {
                parent = other;
            }
        }
        self.crowding[parent].children += 1;
        let from = self.nodes.poses[parent];
        if self.options.relative_probability > 0.0
            && self.rng.random::<f64>() < self.options.relative_probability
        {
            let base = self.rng.random_range(0..count);
            let base_pose = self.nodes.poses[base];
            let others: Vec<usize> = self
                .nodes
                .neighbours(&base_pose, &self.symmetry, self.options.neighbour_angle)
                .into_iter()
                .filter(|&index| index != base)
                .collect();
            if !others.is_empty() {
                let other = self.nodes.poses[others[self.rng.random_range(0..others.len())]];
                return from.compose(&base_pose.inverse()).compose(&other);
            }
        }
        self.walk.propose(&from, &mut self.rng)
    }

    /// Adds a newly found valid grasp (from the exploration or a chain).
    pub(crate) fn add(&mut self, pose: Pose) {
        let neighbours = self
            .nodes
            .neighbours(&pose, &self.symmetry, self.options.neighbour_angle);
        for &index in &neighbours {
            self.crowding[index].neighbours += 1;
        }
        self.nodes.insert(pose);
        self.crowding.push(Crowding {
            neighbours: neighbours.len() as u32,
            children: 0,
        });
    }

    /// Adds an evaluated pose (from the exploration or a chain) that is no valid grasp.
    pub(crate) fn add_failure(&mut self, pose: Pose) {
        // Only the choice among several candidates looks at failures.
        if self.options.candidates > 1 {
            self.failures.insert(pose);
        }
    }

    fn crowded(&self, index: usize) -> u32 {
        self.crowding[index].neighbours + self.crowding[index].children
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::GraspSymmetry;
    use nalgebra::UnitQuaternion;

    /// Grasps on a circle of radius 5 cm about the object's z axis, 0.1 rad apart (5 mm: each
    /// its neighbours' neighbour), every one turned with its place as a body of revolution's
    /// grasps are.
    fn circle(count: usize) -> Vec<Pose> {
        let start = Pose::new(
            Vector3::new(0.05, 0.0, 0.1),
            UnitQuaternion::from_euler_angles(0.3, -0.2, 0.1),
        );
        (0..count)
            .map(|k| {
                let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.1 * k as f64);
                Pose::new(turn * start.position(), turn * start.orientation())
            })
            .collect()
    }

    #[test]
    fn neighbours_respect_the_grippers_symmetry() {
        let grasp = circle(1)[0];
        let half_turn = GraspSymmetry::about_axis(&Vector3::z_axis(), &Vector3::zeros(), 2);
        let turned = grasp.compose(&half_turn.transforms()[1]);
        let mut grid = PoseGrid::new(0.01);
        grid.insert(grasp);
        assert!(!grid.has_neighbour(&turned, GraspSymmetry::none().transforms(), 0.25));
        assert!(grid.has_neighbour(&turned, half_turn.transforms(), 0.25));
        assert_eq!(grid.neighbours(&turned, half_turn.transforms(), 0.25), vec![0]);
    }

    #[test]
    fn relative_moves_follow_the_known_grasps_own_directions() {
        let known = circle(8);
        let options = ExplorationOptions {
            relative_probability: 1.0,
            candidates: 1,
            ..DEFAULT_EXPLORATION
        };
        let mut explorer = Explorer::new(options, 3, &known, vec![Pose::identity()]).unwrap();
        let mut off_the_known = 0;
        for _ in 0..200 {
            let proposal = explorer.propose();
            // Still on the circle, with the orientation of its place on it.
            let angle = proposal.position().y.atan2(proposal.position().x);
            let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle);
            let start = circle(1)[0];
            let expected = Pose::new(turn * start.position(), turn * start.orientation());
            assert!(
                (proposal.position() - expected.position()).norm() < 1e-12,
                "{proposal:?}"
            );
            assert!(proposal.rotation_angle_to(&expected) < 1e-9, "{proposal:?}");
            if known
                .iter()
                .all(|k| (k.position() - proposal.position()).norm() > 1e-9)
            {
                off_the_known += 1;
            }
        }
        assert!(
            off_the_known > 20,
            "relative moves reach past the known grasps: {off_the_known}"
        );
    }

    #[test]
    fn several_candidates_spend_evaluations_on_new_ground() {
        let known = circle(8);
        let failures: Vec<Pose> = circle(8)
            .iter()
            .map(|g| Pose::new(g.position() + Vector3::new(0.0, 0.0, 0.012), *g.orientation()))
            .collect();
        let new_fraction = |candidates: usize| {
            let options = ExplorationOptions {
                candidates,
                ..DEFAULT_EXPLORATION
            };
            let mut explorer = Explorer::new(options, 5, &known, vec![Pose::identity()]).unwrap();
            for failure in &failures {
                explorer.add_failure(*failure);
            }
            let mut seen = PoseGrid::new(0.01);
            for pose in known.iter().chain(&failures) {
                seen.insert(*pose);
            }
            let new = (0..400).filter(|_| {
                let proposal = explorer.propose();
                !seen.has_neighbour(&proposal, &[Pose::identity()], 0.25)
            });
            new.count() as f64 / 400.0
        };
        let (one, several) = (new_fraction(1), new_fraction(6));
        assert!(several > 2.0 * one && several > 0.3, "one {one}, six {several}");
    }
}
