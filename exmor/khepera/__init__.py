"""The link to a Khepera I: the serial protocol, the driver, and the kinematic twin.

Nothing here knows about rules, behaviours or maps: this package moves bytes and models
the robot's body; what the bytes mean for control is decided above it.
"""
