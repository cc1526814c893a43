"""IR calibration: the profiles a run reads its sensors with, and how they are measured.

The package spans two layers, on purpose. `profile`, `profile_file`, `measure` and
`guide` know nothing of the robot link (a run, the options and the window use profiles
without loading the twin); `twin` builds the calibration twin and its driver, so it
stands on exmor.khepera. The package as a whole sits just above
exmor.khepera in the layers contract, and a contract of its own keeps its lower modules
free of the link (pyproject.toml). Importing the package gives the profile API only.
"""

from exmor.calibration.profile import (BUILTIN_LIGHTS, MAX_RAW, CalibrationError,
                                       CalibrationProfile, SensorTable)
from exmor.calibration.profile_file import (builtin_profile, load_profile, parse_profile,
                                            save_profile)

__all__ = ["BUILTIN_LIGHTS", "MAX_RAW", "CalibrationError", "CalibrationProfile",
           "SensorTable", "builtin_profile", "load_profile", "parse_profile", "save_profile"]
