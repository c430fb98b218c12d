"""MuJoCo as an independent plant for the quadbal controller.

- `write_mjcf(model, options)`: the MJCF of a quadbal model (`mjcf` says how the massless hip,
  the foot point and radius, the cone and the solver settings are chosen);
- `to_mujoco` / `from_mujoco`: the explicit state conversion between MuJoCo's free joint and
  the project's q = [x, y, z, yaw, pitch, roll, q_L], v = dq/dt;
- `MujocoPlant`: the plant a `quadbal.Simulation` runs on;
- `run(scenario, out)` and `python -m quadbal.mujoco SCENARIO --out DIR`: a scenario with the
  controller in the loop, writing the same `timeseries.csv`, `summary.json` and figures as
  `quadbal simulate`.
"""

from .coordinates import from_mujoco, to_mujoco, velocity_map, velocity_map_dot
from .mjcf import ContactOptions, write_mjcf
from .plant import MujocoPlant
from .runner import run

__all__ = [
    "ContactOptions",
    "MujocoPlant",
    "from_mujoco",
    "run",
    "to_mujoco",
    "velocity_map",
    "velocity_map_dot",
    "write_mjcf",
]
