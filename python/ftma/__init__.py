"""ftma for Python: many JSBSim-format aircraft flown together by ftma's executor.

`Fleet(aircraft, n)` holds `n` instances of one aircraft (a JSBSim aircraft name under the
JSBSim root, or a path to its XML file), read and written by JSBSim property name with
JSBSim's meanings (a bare indexed name is index 0), trimmed and flown together on the CPU.
"""

from ._ftma import Fleet, __version__

__all__ = ["Fleet", "__version__"]
