"""Guiding the user through a calibration on a real robot, one placement at a time.

On the twin the program places the robot itself; on a real robot a person does, told
where for each sensor and distance, and may stop at any step.
"""

from __future__ import annotations

from typing import TextIO

from exmor.body import SENSOR_NAMES


class CalibrationAborted(Exception):
    """The user chose to stop; nothing is written."""


class GuidedPositioner:
    """Asks the user to put the robot where the measurement needs it."""

    def __init__(self, ask: TextIO, answers: TextIO,
                 sensor_names: tuple[str, ...] = SENSOR_NAMES) -> None:
        self.ask = ask
        self.answers = answers
        self.sensor_names = sensor_names  # the robot's (Body.sensor_names)
        self.steps = 0

    def wait_for_user(self, instruction: str) -> None:
        self.steps += 1
        self.ask.write(f"{instruction}\n  Press Enter when it is there (q and Enter to stop): ")
        self.ask.flush()
        reply = self.answers.readline()
        if reply == "" or reply.strip().lower() in ("q", "quit"):
            raise CalibrationAborted("calibration stopped by the user; nothing was written")

    def clear(self) -> None:
        self.wait_for_user("Put the robot on the floor with nothing within 20 cm of it "
                           "(the noise floor is read there).")

    def place(self, sensor: int, distance: float) -> None:
        self.wait_for_user(f"Sensor {sensor} ({self.sensor_names[sensor]}): turn the robot so that "
                           f"this sensor faces a white wall squarely, {distance:g} mm from it.")
