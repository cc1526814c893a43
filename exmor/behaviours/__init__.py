"""The behaviour architecture: levels that propose commands, and the arbiter that picks one.

    percept ──▶ avoid ─┐
            ──▶ forward ├──▶ Arbiter.tick ──▶ TickResult(command, level, fired, …)
            ──▶ map (passive: feeds the map, never commands)
            ──▶ goal ──┘                          │
                                wheel_speeds(command, wheel_base, limit) ──▶ D,l,r

Units and signs as in the rule language: v mm/s, phi deg/s positive turning RIGHT, ir
distances mm (inf when nothing is seen), alpha/beta deg positive to the right. Poses and
goals live in the start frame (x ahead, y left, heading counter-clockwise). No robot, Qt
or I/O here; the reference is docs/behaviours.md.
"""

from exmor.behaviours.arbitration import Arbiter, TickResult, build_stack
from exmor.behaviours.command import STOP, MotionCommand, command_of_wheels, wheel_speeds
from exmor.behaviours.controllers import ControlOutput, Controller, DecisionTreeController
from exmor.behaviours.levels import (ARRIVED, LEVEL_ORDER, AvoidLevel, ForwardLevel,
                                     GoalLevel, Level, MapLevel, MapSink, Proposal)
from exmor.behaviours.odometry import Odometry, arc_step, counter_step
from exmor.behaviours.percept import (Goal, GoalGeometry, Percept, Pose, goal_geometry,
                                      wrap_degrees, wrap_radians)
from exmor.behaviours.registry import (ENTRY_POINT_CONTROLLERS, ENTRY_POINT_LEVELS,
                                       PluginError, available_controllers, available_levels,
                                       load_controller, load_level)

__all__ = [
    "ARRIVED", "ENTRY_POINT_CONTROLLERS", "ENTRY_POINT_LEVELS", "LEVEL_ORDER", "STOP",
    "Arbiter", "AvoidLevel", "ControlOutput", "Controller", "DecisionTreeController",
    "ForwardLevel", "Goal", "GoalGeometry", "GoalLevel", "Level", "MapLevel", "MapSink",
    "MotionCommand", "Odometry", "Percept", "PluginError", "Pose", "Proposal", "TickResult",
    "arc_step", "available_controllers", "available_levels", "build_stack",
    "command_of_wheels", "counter_step", "goal_geometry", "load_controller", "load_level",
    "wheel_speeds", "wrap_degrees", "wrap_radians",
]
