"""Type stubs of graspmc._native, the PyO3 module over the Rust library.

A pose is 7 floats ``x, y, z, qw, qx, qy, qz``; array arguments take anything numpy reads
(lists included) and are converted to float64; outputs are numpy arrays.
"""

from os import PathLike
from typing import Any, Callable, Dict, List, Literal, Optional, Sequence, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

_Path = Union[str, PathLike]
_Float = NDArray[np.float64]

STATUS_NAMES: List[str]
"""The verdicts by code: ``Evaluations.statuses[i]`` indexes this list."""
VERSION: str

class GraspmcError(Exception):
    """A failure reported by the graspmc library; the message is the library's."""

class InvalidArgument(GraspmcError, ValueError):
    """An argument the graspmc library refused; the message says why."""

def pose_compose(outer: ArrayLike, inner: ArrayLike) -> _Float:
    """``outer ∘ inner``: apply ``inner``, then ``outer`` (object in world ∘ grasp in object)."""

def pose_inverse(pose: ArrayLike) -> _Float:
    """The inverse pose."""

def pose_transform_point(pose: ArrayLike, point: ArrayLike) -> _Float:
    """Maps a point of the pose's child frame into its parent frame."""

def pose_to_matrix(pose: ArrayLike) -> _Float:
    """The 4×4 homogeneous matrix of a pose."""

def pose_from_matrix(matrix: ArrayLike) -> _Float:
    """The pose of a 4×4 homogeneous matrix (rotation orthonormal within 1e-6)."""

def pose_to_dual_quaternion(pose: ArrayLike) -> _Float:
    """The unit dual quaternion of a pose: real part ``w x y z``, then dual part."""

def pose_from_dual_quaternion(dual: ArrayLike) -> _Float:
    """The pose of a unit dual quaternion (8 floats)."""

class Gripper:
    """A gripper: its URDF model and grasp spec. Immutable; shareable between threads."""

    @staticmethod
    def load_urdf(
        path: _Path, spec: Optional[_Path] = None, search_paths: Sequence[_Path] = ()
    ) -> "Gripper":
        """Loads a URDF; ``spec`` is a TOML grasp spec (None: inferred from the URDF)."""
    @staticmethod
    def bundled() -> "Gripper":
        """The bundled parallel-jaw gripper."""
    def spec_toml(self) -> str:
        """The grasp spec in use, as TOML."""
    @property
    def approach_axis(self) -> _Float:
        """The approach axis in the gripper frame (3 floats, unit)."""
    @property
    def finger_names(self) -> List[str]:
        """The fingers' names, in the spec's order."""
    @property
    def joint_names(self) -> List[str]:
        """The joints' names, in the order of ``joint_values``."""

class Object:
    """The object to grasp: welded mesh (metres), centre of mass, torque scale. Immutable."""

    @staticmethod
    def load_mesh(path: _Path, unit_scale: float = 1.0) -> "Object":
        """Loads an STL, OBJ or DAE mesh whose unit is ``unit_scale`` metres."""
    @staticmethod
    def from_triangles(vertices: ArrayLike, triangles: ArrayLike, unit_scale: float = 1.0) -> "Object":
        """An object from (V, 3) vertices and (T, 3) integer triangles (counter-clockwise outside)."""
    @staticmethod
    def bundled(name: Literal["pitcher", "pan", "plate"]) -> "Object":
        """A bundled object."""
    @property
    def center_of_mass(self) -> _Float: ...
    @property
    def torque_scale(self) -> float:
        """ρ: the largest distance from the centre of mass to the surface."""
    @property
    def volume(self) -> Optional[float]:
        """The enclosed volume, None when the surface is not watertight."""
    @property
    def warnings(self) -> List[str]: ...
    @property
    def vertices(self) -> _Float: ...
    @property
    def triangles(self) -> NDArray[np.uint32]: ...

class Evaluation:
    """The evaluation of one pose."""

    status: Literal["valid", "collision", "no_contact", "no_force_closure"]
    epsilon: float
    contacts: _Float
    """(K, 6): contact points (object frame), then inward unit normals."""
    joint_values: _Float

class Evaluations:
    """The evaluations of N poses, as arrays."""

    statuses: NDArray[np.int8]
    """(N,) codes indexing STATUS_NAMES: 0 valid, 1 collision, 2 no contact, 3 no force closure."""
    epsilons: _Float
    contacts: _Float
    """(M, 6): every pose's contacts, pose after pose."""
    contact_counts: NDArray[np.int64]
    joint_values: _Float
    """(N, J) joint values where the fingers stopped (J = 0 for callback evaluators)."""
    def __len__(self) -> int: ...

class Evaluator:
    """A grasp evaluator. Immutable; shareable by threads and learners."""

    @staticmethod
    def builtin(gripper: Gripper, object: Object, **options: Any) -> "Evaluator":
        """The built-in evaluator. Options: friction, cone_edges, torsional_friction,
        gws_method ("fast" or "hull"), contact_prediction, contacts_per_finger, closing_step,
        closing_tolerance, exact_link_meshes."""
    @staticmethod
    def from_contacts(
        contacts_of: Callable[[_Float], ArrayLike],
        object: Optional[Object] = None,
        *,
        center_of_mass: Optional[ArrayLike] = None,
        torque_scale: Optional[float] = None,
        **options: Any,
    ) -> "Evaluator":
        """An evaluator whose contacts (K, 6) come from ``contacts_of(pose)``; graspmc computes ε."""
    @staticmethod
    def from_quality(quality_of: Callable[[_Float], float]) -> "Evaluator":
        """An evaluator whose ε is ``quality_of(pose)`` (finite, >= 0)."""
    def evaluate(self, poses: ArrayLike) -> Any:
        """One pose (7,) gives an Evaluation; (N, 7) gives Evaluations."""

class Demonstrations:
    """Demonstrations found by ``demonstrate``."""

    poses: _Float
    qualities: _Float
    surface_points: _Float
    outcome: Literal["complete", "too_few", "cancelled"]
    stats: Dict[str, Any]
    def __len__(self) -> int: ...

def demonstrate(
    evaluator: Evaluator,
    object: Object,
    *,
    allow_fewer: bool = False,
    progress: Optional[Callable[..., Optional[bool]]] = None,
    **options: Any,
) -> Demonstrations:
    """Finds demonstrations in simulation. Options: count, seed, approach_axis, max_tilt,
    tilt_rings, ring_directions, rolls, depth_range, depth_steps, min_separation,
    surface_spacing, max_surface_points. ``progress(**report)`` returning True stops."""

def gws_quality(
    contacts: ArrayLike,
    *,
    torque_reference: Optional[ArrayLike] = None,
    torque_scale: float = 1.0,
    **options: Any,
) -> Dict[str, Any]:
    """The GWS quality of (K, 6) contacts: epsilon, force_closure, rank, wrench_count,
    min_signed_distance, volume, facet_count, path. Options as ``Evaluator.builtin``'s friction."""

class Learner:
    """The grasp learner (one chain on grasp poses, target ε). One thread at a time."""

    def __init__(self, evaluator: Evaluator, demonstrations: ArrayLike, **options: Any) -> None:
        """Options: algorithm ("kameleon", the paper's learner, when absent; "random_walk";
        "default", graspmc's default learner), chains, exploration_proposals,
        exploration_position_step, exploration_rotation_step, exploration_neighbour_distance,
        exploration_neighbour_angle, exploration_tournament, exploration_candidates,
        exploration_relative_probability, bias, sketch_size, strong_valid, sketch_max_evaluations,
        sketch_seed, sketch_position_step, sketch_rotation_step, translation_weight,
        kernel_length_unit, kernel_width, burn_in, subsample_size, scale, learn_scale,
        position_noise, rotation_noise, walk_position_step, walk_rotation_step,
        dart_probability, dart_radius, region_covariances (N, 6, 6), seed."""
    def run(
        self, iterations: int = 1000, progress: Optional[Callable[..., Optional[bool]]] = None
    ) -> Literal["completed", "cancelled"]:
        """Runs the chain; ``progress(**report)`` after every iteration, True stops it."""
    def grasps(self) -> Dict[str, NDArray[Any]]:
        """poses (G, 7), qualities (G,), visits (G,), first_iterations (G,)."""
    def found(self) -> Dict[str, Any]:
        """Every distinct valid grasp evaluated: poses (F, 7), qualities (F,), evaluations (F,),
        phases (list of "sketch", "burn_in", "sampling")."""
    def chain(self) -> Dict[str, _Float]:
        """poses (C, 7), qualities (C,)."""
    def stats(self) -> Dict[str, Any]: ...
    @property
    def evaluator(self) -> Evaluator: ...

class Sampler:
    """An MCMC chain over R^d targeting a Python log density. One thread at a time."""

    def __init__(self, log_density: Callable[[_Float], float], start: ArrayLike, **options: Any) -> None:
        """Options: algorithm, seed, burn_in, proposal_scale, noise, subsample_size,
        kernel_width, learn_scale, dart_probability, dart_radius, dart_modes, dart_covariances."""
    def run(self, iterations: int) -> _Float:
        """The next ``iterations`` states, (iterations, d)."""
    def stats(self) -> Dict[str, Any]: ...

