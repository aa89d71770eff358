"""Type stubs of the native module ``poise._poise`` (Rust, pyo3). Units: SI, task-space
frame (x forward, y left, z up). Arrays: float64; N = samples, F = frames, M = markers."""
from typing import Any, Dict, List, Mapping, Optional, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
Scalars = Union[float, ArrayLike]
Columns = Dict[str, Any]

__version__: str

class PoiseError(ValueError): ...
class InputError(PoiseError): ...
class MissingMarkerError(InputError): ...
class SettingsError(PoiseError): ...
class FileError(PoiseError): ...

def default_settings(which: str) -> Dict[str, Any]:
    """Documented defaults of "saddle", "gait", "assessor", "front_end" or "subject"."""

def code_names() -> Dict[str, List[str]]: ...

def saddle_frame(
    left: ArrayLike, right: ArrayLike, h_left: Scalars, h_right: Scalars, *,
    settings: Optional[Mapping[str, Any]] = ..., errors: str = ...,
) -> Columns:
    """Saddle frames (Tiseo 2018 eq. 1, A.2-A.5). left, right (N, 2) m; h_* m.
    Returns origin (N, 2) m, x_axis, y_axis (N, 2), heading (N,) rad, cop_distance m, t,
    valid, error. errors="nan" leaves NaN rows instead of raising."""

def saddle_evaluate(
    left: ArrayLike, right: ArrayLike, h_left: Scalars, h_right: Scalars,
    com: ArrayLike, com_velocity: ArrayLike, mass: Scalars, *,
    settings: Optional[Mapping[str, Any]] = ..., errors: str = ...,
) -> Columns:
    """Saddle space per posture: saddle_point (N, 2) m, heading rad, cop_distance m,
    com_ss / com_velocity_ss (N, 3) m, m/s, side (0 left, 1 right), out_of_reach,
    h_com m, potential_energy J, force (N, 2) N, omega0 1/s, xcom / xcom_ss (N, 2) m,
    com_inside, com_margin m, com_nearest (N, 2) m, xcom_inside, xcom_margin m,
    xcom_nearest, bos_r_left, bos_r_right m, valid, error."""

def bos_margin(
    left: ArrayLike, right: ArrayLike, h_left: Scalars, h_right: Scalars, points: ArrayLike, *,
    settings: Optional[Mapping[str, Any]] = ..., errors: str = ...,
) -> Columns:
    """Signed distance (m, + inside) of points (N, 2) to each posture's BoS (eq. 9)."""

def extrapolated_com(com: ArrayLike, com_velocity: ArrayLike, length: Scalars, *, gravity: float = ...) -> np.ndarray:
    """XCoM = c + v / sqrt(g / l) (Hof 2005), (N, 2) m."""

def leg_heights(cop: ArrayLike, leg_length: Scalars, com: ArrayLike) -> Columns:
    """h_CoM = sqrt(h^2 - |c - p|^2) (eq. 3), m; NaN + overshoot (m) out of reach."""

def gait_trajectory(t: ArrayLike, *, settings: Optional[Mapping[str, Any]] = ...) -> Columns:
    """CoM trajectory of eq. 5-7 at times t (s): com, com_velocity (N, 3), left, right (N, 2),
    stance, support (0 left, 1 right), step_index, swing_clamped."""

def assess(
    t: Scalars, com: ArrayLike, left_cop: ArrayLike, right_cop: ArrayLike, *,
    com_velocity: Optional[ArrayLike] = ..., com_acceleration: Optional[ArrayLike] = ...,
    left_contact: Optional[ArrayLike] = ..., right_contact: Optional[ArrayLike] = ...,
    cop: Optional[ArrayLike] = ..., subject: Optional[Mapping[str, Any]] = ...,
    settings: Optional[Mapping[str, Any]] = ..., threads: Optional[int] = ...,
    min_chunk: int = ..., warmup: int = ...,
) -> Columns:
    """The Assessor over N samples: verdict columns (N,) / (N, 2), codes + reason_names.
    threads: worker threads (None: every core, 1: serial); runs of >= 2 * min_chunk
    samples (default 20000) are chunked, each chunk warmed up over `warmup` samples
    (default 2048) and re-run from the true state when the seam check fails, so the
    verdicts equal the serial run's. Also returns _bounds (chunk boundaries) and _rerun
    (bool per seam: chunk re-run)."""

def assess_markers(
    labels: List[str], markers: ArrayLike, rate: float, *, t0: float = ...,
    plates: Optional[ArrayLike] = ..., subject: Optional[Mapping[str, Any]] = ...,
    preset: str = ..., mapping: Optional[Mapping[str, str]] = ...,
    settings: Optional[Mapping[str, Any]] = ..., front_end: Optional[Mapping[str, Any]] = ...,
    threads: Optional[int] = ..., min_chunk: int = ..., warmup: int = ...,
) -> Dict[str, Columns]:
    """Marker frames -> front end (serial) -> Assessor (chunked as in assess):
    {"verdicts", "events", "steps"}; verdicts also carry _bounds and _rerun."""

def import_c3d(path: str) -> Dict[str, Any]: ...
def read_mcap(path: str) -> Dict[str, Any]: ...
def write_mcap(path: str, recording: Mapping[str, Any], *, compression: str = ...) -> int: ...
def assess_mcap(
    path: str, *, preset: str = ..., subject: Optional[Mapping[str, Any]] = ...,
    settings: Optional[Mapping[str, Any]] = ..., front_end: Optional[Mapping[str, Any]] = ...,
) -> Dict[str, Any]: ...

def capture_points(com: ArrayLike, com_velocity: ArrayLike, *, ground_z: float = ..., gravity: float = ..., errors: str = ...) -> Columns:
    """LIPM capture point xi = c + v / omega0, omega0 = sqrt(g / (c_z - ground_z)) (Koolen 2012):
    capture_point (N, 2) m, omega0 (N,) 1/s."""

def fpe_planar(x: ArrayLike, h: Scalars, vx: Scalars, vz: Scalars, *, mass: float, inertia: float,
               gravity: float = ..., errors: str = ...) -> Columns:
    """Planar foot placement estimator (Wight 2008): distance, from_pivot (m), leg_angle (rad),
    rate_after (rad/s), kinetic_before/after (J)."""

def step_advice(pivot: ArrayLike, com: ArrayLike, com_velocity: ArrayLike, heading: Scalars, *,
                mass: float = ..., height: float = ..., settings: Optional[Mapping[str, Any]] = ...,
                errors: str = ...) -> Columns: ...

def biped_fk(joints: ArrayLike, *, pelvis: Optional[ArrayLike] = ..., height: float = ...) -> Dict[str, Any]:
    """FK of the 14-DOF biped: joints (N, 14) rad (left hip yaw, roll, pitch, knee, ankle pitch,
    roll, toe, then right); left/right (N, 7, 3) m: the six joint frames' origins and the meta."""

def floating_forward(theta: ArrayLike, *, support: str = ..., anchor: Optional[ArrayLike] = ..., height: float = ...) -> np.ndarray:
    """Task vector (N, 17) of the 15-DOF floating-support model (seed 001 eq. 8.36)."""

def ik_track(theta0: ArrayLike, x_ref: ArrayLike, *, xdot_ref: Optional[ArrayLike] = ..., dt: float = ...,
             support: str = ..., anchor: Optional[ArrayLike] = ..., height: float = ...,
             settings: Optional[Mapping[str, Any]] = ...) -> Columns: ...

def straight_walk_plan(n_steps: int, step_length: float, step_width: float, *, first: str = ...) -> Dict[str, np.ndarray]:
    """Footsteps (K, 3) [x m, y m, yaw rad] and sides (K,) (0 left, 1 right) of a straight walk."""

def zmp_reference(steps: ArrayLike, sides: ArrayLike, t: ArrayLike, *, timing: Optional[Mapping[str, float]] = ...,
                  zmp_offset: tuple = ...) -> np.ndarray:
    """ZMP reference (N, 2) m of a footstep plan at times t (s); timing: single_support,
    double_support, initial_stand, final_stand (s)."""

def preview_gains(*, preview: int = ..., settings: Optional[Mapping[str, Any]] = ...) -> Dict[str, Any]:
    """Kajita preview gains: gi, gx (3,), gp (preview,), iterations (Riccati)."""

def preview_simulate(zmp_ref: ArrayLike, *, com0: Optional[tuple] = ..., settings: Optional[Mapping[str, Any]] = ...) -> Columns:
    """Preview control (1.6 s of preview at 5 ms) over zmp_ref (N, 2) m: com, com_velocity,
    com_acceleration, zmp, jerk (N, 2)."""

def lqr_closed_form(steps: ArrayLike, sides: ArrayLike, t: ArrayLike, *, x0: Optional[tuple] = ...,
                    timing: Optional[Mapping[str, float]] = ..., settings: Optional[Mapping[str, Any]] = ...) -> Columns:
    """Tedrake closed-form LQR CoM for a footstep plan: com, com_velocity, com_acceleration, zmp (N, 2)."""

def polygon_margin(vertices: ArrayLike, points: ArrayLike) -> np.ndarray:
    """Signed distance (m, + inside) of points (N, 2) to the convex hull of vertices (K <= 64, 2)."""
