"""ftma for Python: many JSBSim-format aircraft flown together by ftma's executor.

* `Fleet(aircraft, n)`: `n` instances of one aircraft (a JSBSim aircraft name under the JSBSim
  root, or a path to its XML file), read and written by JSBSim property name with JSBSim's
  meanings (a bare indexed name is index 0), trimmed, flown, snapshot and restored together.
* `ManeuverVectorEnv(num_envs, config=...)` and `ManeuverEnv(config=...)` (registered as
  ``ftma/Maneuver-v0``): ftma's maneuvering task as Gymnasium environments, configured by the
  TOML keys of ``ftma train``.
* `Policy.load(checkpoint)`: an agent trained by ``ftma train``, acting on observations.
"""

import gymnasium as _gym

from ._ftma import Fleet, Policy, __version__
from .envs import ENV_ID, ManeuverEnv, ManeuverVectorEnv

if ENV_ID not in _gym.registry:
    _gym.register(id=ENV_ID, entry_point="ftma.envs:ManeuverEnv",
                  vector_entry_point="ftma.envs:ManeuverVectorEnv")

__all__ = ["Fleet", "Policy", "ManeuverEnv", "ManeuverVectorEnv", "ENV_ID", "__version__"]
