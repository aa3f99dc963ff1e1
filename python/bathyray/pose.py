"""Vehicle poses: NED world frame W, FRD body frame B.

``pose_ned=(north_m, east_m, down_m, roll_deg, pitch_deg, yaw_deg)`` is what
``dynamics_client render --pose`` takes: position of the body origin in NED metres and
ZYX Euler angles in degrees (R_WB = Rz(yaw) Ry(pitch) Rx(roll)). The quaternion is
computed with the same operations, in the same order, as the C++ client
(proto/frames.cpp, Eigen), so the same numbers give the same request bytes.
"""

from __future__ import annotations

import math
from typing import Optional, Sequence, Union

import numpy as np

from bathyray.v1 import geometry_pb2

PoseNed = Sequence[float]
PoseInput = Union[PoseNed, np.ndarray, geometry_pb2.Pose]

_DEG_TO_RAD = math.pi / 180.0


def quaternion_from_roll_pitch_yaw(roll_rad: float, pitch_rad: float,
                                   yaw_rad: float) -> tuple:
    """(w, x, y, z) of R_WB = Rz(yaw) Ry(pitch) Rx(roll), normalised, bit for bit as
    Eigen's AngleAxis(yaw, Z) * AngleAxis(pitch, Y) * AngleAxis(roll, X) gives it."""
    w1, z1 = math.cos(0.5 * yaw_rad), math.sin(0.5 * yaw_rad)
    w2, y2 = math.cos(0.5 * pitch_rad), math.sin(0.5 * pitch_rad)
    w3, x3 = math.cos(0.5 * roll_rad), math.sin(0.5 * roll_rad)
    # Rz * Ry: the terms with a zero factor are exact zeros.
    aw, ax, ay, az = w1 * w2, -(z1 * y2), w1 * y2, z1 * w2
    # (Rz * Ry) * Rx.
    qw = aw * w3 - ax * x3
    qx = aw * x3 + ax * w3
    qy = ay * w3 + az * x3
    qz = az * w3 - ay * x3
    # Eigen's vectorised squared norm sums (x, y) + (z, w) pairwise.
    norm = math.sqrt((qx * qx + qz * qz) + (qy * qy + qw * qw))
    # + 0.0: no negative zeros (Eigen's product yields +0 where a term cancels).
    return (qw / norm + 0.0, qx / norm + 0.0, qy / norm + 0.0, qz / norm + 0.0)


def pose_from_ned(pose_ned: PoseNed) -> geometry_pb2.Pose:
    """Pose message of (north_m, east_m, down_m, roll_deg, pitch_deg, yaw_deg)."""
    values = [float(v) for v in pose_ned]
    if len(values) != 6 or not all(math.isfinite(v) for v in values):
        raise ValueError("pose_ned must be 6 finite numbers (north_m, east_m, down_m, "
                         f"roll_deg, pitch_deg, yaw_deg), got {tuple(pose_ned)!r}")
    w, x, y, z = quaternion_from_roll_pitch_yaw(values[3] * _DEG_TO_RAD,
                                                values[4] * _DEG_TO_RAD,
                                                values[5] * _DEG_TO_RAD)
    pose = geometry_pb2.Pose()
    pose.position_m.x, pose.position_m.y, pose.position_m.z = values[0], values[1], values[2]
    pose.orientation.w, pose.orientation.x = w, x
    pose.orientation.y, pose.orientation.z = y, z
    return pose


def pose_from_matrix(X_WB: np.ndarray) -> geometry_pb2.Pose:
    """Pose message of a 4 x 4 homogeneous transform X_WB (rotation R_WB, NED metres)."""
    X = np.asarray(X_WB, dtype=np.float64)
    if X.shape != (4, 4) or not np.all(np.isfinite(X)):
        raise ValueError(f"X_WB must be a finite 4 x 4 matrix, got shape {X.shape}")
    R = X[:3, :3]
    if not np.allclose(R @ R.T, np.eye(3), atol=1e-6) or np.linalg.det(R) < 0:
        raise ValueError("X_WB[:3, :3] must be a rotation matrix (orthonormal, det +1)")
    w, x, y, z = _quaternion_from_matrix(R)
    pose = geometry_pb2.Pose()
    pose.position_m.x, pose.position_m.y, pose.position_m.z = (float(v) for v in X[:3, 3])
    pose.orientation.w, pose.orientation.x = w, x
    pose.orientation.y, pose.orientation.z = y, z
    return pose


def _quaternion_from_matrix(R: np.ndarray) -> tuple:
    # Shepperd's method: the largest of w, x, y, z first, for accuracy.
    trace = R[0, 0] + R[1, 1] + R[2, 2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = (0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s)
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2.0 * math.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        q = ((R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s)
    elif R[1, 1] > R[2, 2]:
        s = 2.0 * math.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        q = ((R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        q = ((R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s)
    norm = math.sqrt(sum(v * v for v in q))
    return tuple(float(v) / norm for v in q)


def to_pose(pose_ned: Optional[PoseNed] = None, X_WB: Optional[np.ndarray] = None) -> geometry_pb2.Pose:
    """One of pose_ned or X_WB, as a Pose message."""
    if (pose_ned is None) == (X_WB is None):
        raise ValueError("give exactly one of pose_ned=(n, e, d, roll, pitch, yaw) or X_WB (4 x 4)")
    if X_WB is not None:
        return pose_from_matrix(X_WB)
    if isinstance(pose_ned, geometry_pb2.Pose):
        return pose_ned
    return pose_from_ned(pose_ned)


def matrix_from_pose(pose: geometry_pb2.Pose) -> np.ndarray:
    """4 x 4 X_WB of a Pose message."""
    w, x, y, z = pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z
    X = np.eye(4)
    X[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                 [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                 [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    X[:3, 3] = [pose.position_m.x, pose.position_m.y, pose.position_m.z]
    return X
