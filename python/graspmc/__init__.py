"""graspmc: learning robot grasps from a handful of demonstrations by MCMC sampling.

A grasp is the pose of the gripper frame in the object frame, 7 floats
``x, y, z, qw, qx, qy, qz`` (metres, unit quaternion). The classes and functions here are
the Rust library's, through a thin PyO3 layer (``graspmc._native``): arrays go in as anything
numpy reads and come out as numpy arrays, library errors are :class:`GraspmcError` carrying
the library's message (:class:`InvalidArgument`, also a ``ValueError``, for refused input),
and long calls release the GIL, so Python threads run them in parallel.

``graspmc.dataset`` makes grasp datasets over folders of meshes, locally or on Ray.
"""

from ._native import (
    STATUS_NAMES,
    VERSION,
    Demonstrations,
    Evaluation,
    Evaluations,
    Evaluator,
    GraspmcError,
    Gripper,
    InvalidArgument,
    Learner,
    Object,
    Sampler,
    demonstrate,
    gws_quality,
    pose_compose,
    pose_from_dual_quaternion,
    pose_from_matrix,
    pose_inverse,
    pose_to_dual_quaternion,
    pose_to_matrix,
    pose_transform_point,
)

__version__ = VERSION

__all__ = [
    "STATUS_NAMES",
    "Demonstrations",
    "Evaluation",
    "Evaluations",
    "Evaluator",
    "GraspmcError",
    "Gripper",
    "InvalidArgument",
    "Learner",
    "Object",
    "Sampler",
    "demonstrate",
    "gws_quality",
    "pose_compose",
    "pose_from_dual_quaternion",
    "pose_from_matrix",
    "pose_inverse",
    "pose_to_dual_quaternion",
    "pose_to_matrix",
    "pose_transform_point",
]
