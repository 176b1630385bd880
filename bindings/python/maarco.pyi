"""Type stubs of `maarco`, the MAARCO rover's equations, simulator and linearization.

The numbers are those of the `maarco` command-line tool (`maarco eval`, `maarco
simulate`, `maarco linearize`, `maarco trim`); every name, unit, default and domain comes
from the generated metadata of the model (`maarco models`).
"""

import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, TypedDict, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]
Scenario = Union[str, "os.PathLike[str]"]

class InputError(ValueError):
    """Bad input: the message names the key and what is wrong with it (a parameter's
    domain, an array's shape, a scenario file's line)."""

    key: str
    """`params.rho`, `q[3]`, `inputs.T2`, `controller.T2`, `control_interval`, or a
    scenario file's dotted key (`inputs.T2`)."""
    point: Optional[int]
    """The point of a batched `Model.eval` it is about, else None."""
    file: str
    """For a scenario file's error: the file (`<string>` for TOML text)."""
    line: int
    """For a scenario file's error: the 1-based line (0 when unknown)."""
    column: int
    """For a scenario file's error: the 1-based column (0 when unknown)."""
    t: Optional[float]
    """For a bad controller output: the sample time."""
    partial: Optional[Dict[str, Array]]
    """For a bad controller output: the rows so far, as `simulate` returns them."""

class SimulationError(RuntimeError):
    """A run that failed (the integration) or found no answer (no trim point)."""

    t: Optional[float]
    """When it failed [s], if known."""
    partial: Optional[Dict[str, Array]]
    """For `simulate`: the rows up to the failure, as `simulate` returns them."""

class ParamInfo(TypedDict):
    name: str
    unit: str
    default: Optional[float]
    """None for a derived parameter (its default is `formula`)."""
    formula: Optional[str]
    derived: bool
    domain: str
    """`"positive"`, `"non-negative"` or `"any"`."""
    description: str

class InputInfo(TypedDict):
    name: str
    unit: str
    default: float
    input: str
    """The input it belongs to: `x_p` for `x_p_d`, `vF` for `vF_x`."""
    kind: str
    """`"applied"`, `"prescribed"` or `"vector"`."""
    index: int
    """Which derivative of a prescribed motion, or which component of a vector."""
    description: str

class ControlState(TypedDict):
    q: Array
    """x, y, z [m], phi, theta, psi [rad] (the angles continuous in time)."""
    u: Array
    """u1..u3 [m/s], u4..u6 [rad/s]."""
    quaternion: Array
    """qw, qx, qy, qz (rotation R -> O)."""
    inputs: Dict[str, float]
    """The scenario's own scalar inputs at t (before the controller's)."""

Controller = Callable[[float, ControlState], Optional[Mapping[str, Union[float, Sequence[float]]]]]

def models() -> List[str]:
    """The vehicle models' names (`maarco`, `maarco_strip`)."""

class Model:
    """A vehicle model: its metadata and `eval`."""

    def __init__(self, name: str = "maarco") -> None:
        """The model called `name`; `InputError` for an unknown name."""
    @property
    def name(self) -> str: ...
    @property
    def title(self) -> str: ...
    @property
    def params(self) -> List[ParamInfo]:
        """The parameters, `maarco models` order."""
    @property
    def inputs(self) -> List[str]:
        """The scalar input names: `T2`, ..., `x_p`, `x_p_d`, `x_p_dd`, ..., `vF_x`, ..., `aF_z`."""
    @property
    def input_details(self) -> List[InputInfo]: ...
    @property
    def configuration_inputs(self) -> List[str]:
        """The inputs `M` depends on: the keys of `dM_dinputs`."""
    @property
    def coordinates(self) -> List[str]: ...
    @property
    def speeds(self) -> List[str]: ...
    def eval(
        self,
        q: ArrayLike,
        u: ArrayLike,
        inputs: Optional[Mapping[str, ArrayLike]] = None,
        params: Optional[Mapping[str, ArrayLike]] = None,
        jacobians: bool = False,
        threads: Optional[int] = None,
        copy_m: bool = False,
    ) -> Dict[str, Any]:
        """`M`, `f`, `qdot` (and with `jacobians=True` `df_dq`, `df_du`, `dqdot_dq`,
        `dqdot_du`, `df_dinputs`, `dM_dinputs`) at one point, `q`, `u` of shape (6,), or
        at N points, (N, 6); `inputs` and `params` map names to a number or an (N,)
        array. Bit for bit `maarco eval`'s numbers. Raises `InputError` (for a batch, at
        the lowest failing point).

        When the parameters and the configuration inputs (`configuration_inputs`) are
        shared by every point, `M` and each `dM_dinputs` entry are the same at every
        point: computed once and returned as a read-only (N, 6, 6) view of one 6x6
        matrix (stride 0 along N, as `numpy.broadcast_to` makes; indexing and
        `np.linalg.solve(M, f[..., None])` work as on a full array). `copy_m=True`
        returns N writable copies instead.

        The batch runs without the interpreter on several threads, contiguous chunks of
        points: `threads=None` or 0 is automatic (one thread per 4096 points, up to the
        cores) unless the environment variable `MAARCO_THREADS` gives a number; the
        results are the same bits whatever the count."""

def simulate(
    scenario: Scenario,
    model: Optional[str] = None,
    controller: Optional[Controller] = None,
    control_interval: Optional[float] = None,
) -> Dict[str, Array]:
    """Run a scenario (a TOML file's path or text) as `maarco simulate` does; the rows as
    columns named as the CSV header. `controller(t, state)` is called every
    `control_interval` seconds (default: the output interval), its outputs held until
    the next call. Raises `InputError`, `SimulationError`, or the controller's own
    exception with `t` and `partial` set."""

def linearize(scenario: Scenario, at: float = 0.0, model: Optional[str] = None) -> Dict[str, Any]:
    """`maarco linearize --at`'s JSON with NumPy matrices; on top `A`, `B` (local
    attitude coordinates), `state_names`, `input_names`, `eigenvalues`."""

def trim(scenario: Scenario, model: Optional[str] = None) -> Dict[str, Any]:
    """`maarco trim`'s JSON with NumPy arrays: `linearize`'s keys at the trim point, and
    `trim` (`u`, `residual`, `iterations`, ...)."""
