"""ExmoR: experiments with mobile robots.

A testing tool for control algorithms on a Khepera I mini-robot, after Lehmann,
Ritzschke and Meffert (1999). The robot is reached over its serial protocol; when none
is attached, a kinematic twin answers the same bytes.
"""

__version__ = "0.1.0"
