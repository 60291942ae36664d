//! The exploration of graspmc's default learner (docs/design.md, "The learner"): a search that
//! grows the set of valid grasps from its frontier, beside the chains and without touching them.

use std::collections::HashMap;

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
    /// ...and their orientations at most this angle apart (radians).
    pub neighbour_angle: f64,
    /// Grasps drawn for each parent choice, the least crowded taken.
    pub tournament: usize,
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

/// The exploration of graspmc's default learner: 9 proposals per chain iteration, steps
/// 6 mm and 0.025 rad, neighbours within 1 cm and 0.25 rad (the coverage tolerances),
/// parents chosen by tournaments of 16.
pub const DEFAULT_EXPLORATION: ExplorationOptions = ExplorationOptions {
    proposals_per_iteration: 9,
    steps: WalkSteps {
        position: 0.006,
        rotation: 0.025,
    },
    neighbour_distance: 0.01,
    neighbour_angle: 0.25,
    tournament: 16,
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
        if self.tournament == 0 {
            return Err(super::options::invalid(
                "exploration_tournament",
                "must be at least 1",
            ));
        }
        Ok(())
    }
}

/// A valid grasp the exploration may branch from.
#[derive(Clone, Debug)]
struct Node {
    pose: Pose,
    /// Known valid grasps within the neighbourhood, this one not counted.
    neighbours: u32,
    /// Proposals branched from it.
    children: u32,
}

/// The frontier search: every valid grasp known (the demonstrations, the chains' and its own
/// finds) is a node; each proposal steps from a parent chosen as the least crowded
/// (neighbours plus proposals already made from it) of a few nodes drawn uniformly, so the
/// search keeps growing where the known set is thin. It samples no density: its proposals are
/// found grasps, never chain states.
pub(crate) struct Explorer {
    options: ExplorationOptions,
    walk: PoseRandomWalk,
    rng: ChaCha8Rng,
    nodes: Vec<Node>,
    /// The nodes by cube of side `neighbour_distance` their position lies in.
    cells: HashMap<[i64; 3], Vec<usize>>,
}

impl Explorer {
    /// An exploration seeded with `seed`, growing from `valid` (valid grasps).
    pub(crate) fn new(options: ExplorationOptions, seed: u64, valid: &[Pose]) -> Result<Self, LearnerError> {
        let mut explorer = Self {
            options,
            walk: options.steps.walk()?,
            rng: ChaCha8Rng::seed_from_u64(seed),
            nodes: Vec::new(),
            cells: HashMap::new(),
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

    /// The next proposal, stepped from the least crowded of a tournament of nodes.
    pub(crate) fn propose(&mut self) -> Pose {
        let count = self.nodes.len();
        let mut parent = self.rng.random_range(0..count);
        for _ in 1..self.options.tournament {
            let other = self.rng.random_range(0..count);
            if self.crowding(other) < self.crowding(parent) {
                parent = other;
            }
        }
        self.nodes[parent].children += 1;
        let from = self.nodes[parent].pose;
        self.walk.propose(&from, &mut self.rng)
    }

    /// Adds a newly found valid grasp (from the exploration or a chain).
    pub(crate) fn add(&mut self, pose: Pose) {
        let cell = self.cell(&pose);
        let mut neighbours = 0;
        // Neighbours lie in the cell or the 26 around it.
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let Some(members) = self.cells.get(&[cell[0] + dx, cell[1] + dy, cell[2] + dz]) else {
                        continue;
                    };
                    for &index in members {
                        let node = &mut self.nodes[index];
                        if (node.pose.position() - pose.position()).norm() <= self.options.neighbour_distance
                            && node.pose.rotation_angle_to(&pose) <= self.options.neighbour_angle
                        {
                            node.neighbours += 1;
                            neighbours += 1;
                        }
                    }
                }
            }
        }
        self.cells.entry(cell).or_default().push(self.nodes.len());
        self.nodes.push(Node {
            pose,
            neighbours,
            children: 0,
        });
    }

    fn cell(&self, pose: &Pose) -> [i64; 3] {
        let side = self.options.neighbour_distance;
        let at = |x: f64| (x / side).floor() as i64;
        [
            at(pose.position().x),
            at(pose.position().y),
            at(pose.position().z),
        ]
    }

    fn crowding(&self, index: usize) -> u32 {
        self.nodes[index].neighbours + self.nodes[index].children
    }
}
