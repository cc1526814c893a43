"""The e-puck's ASCII "advanced sercom" protocol (GCtronic's standard firmware) as data.

The framing is the Khepera's (a letter, comma-separated decimals, a reply starting with
the letter in lower case and ending CR LF), but the letters mean other things: `P` and `Q`
set and read the step counters (the Khepera's `G` and `H`), `V` answers the version on two
lines, `B` and `F` switch the body and front LEDs, `S` stops and turns the LEDs off, and
there is no move-to-position command. Speeds are motor steps per second (1000 steps turn
a wheel once); the eight proximity and ambient values are 12-bit. A refused command is
answered `z,Command not found`. Where each fact comes from: docs/robots.md.
"""

from __future__ import annotations

import re

from exmor.khepera.protocol import INT32, CommandTable, spec

INT16 = (-(2**15), 2**15 - 1)
STEPS_PER_S = (-1000, 1000)  # the e-puck1's clamp; ExmoR drives the e-puck2 within it too
TWELVE_BIT = (0, 4095)  # the proximity and ambient converters
LED_STATE = (0, 2)  # 0 off, 1 on, 2 toggle (the firmware toggles on anything above 1)
FREE_TEXT = re.compile(r"[ -+\--~]{1,80}\Z")
"""One field of printable text without commas: `Version 1.2.2 August 2008 GCtronic`."""

ERROR_REPLY = b"z,Command not found"

BANNER = (b"\x0c\x07WELCOME to the SerCom protocol on e-Puck\r\n"
          b"the EPFL education robot type \"H\" for help\r\n")
"""What the firmware prints when sercom starts (power-up, reset, selector change)."""

BANNER_MARKER = b"WELCOME"
"""A line holding this, in place of a reply, means the robot restarted."""

EPUCK = CommandTable("e-puck", {
    s.letter: s
    for s in (
        spec("B", "switch the body LED (0 off, 1 on, 2 toggle)", "state", (LED_STATE,),
             toggle=(0, 2)),
        spec("C", "read the selector position (0..15)", reply=((0, 15),)),
        spec("D", "set the wheel speeds (steps per second)", "left,right", (STEPS_PER_S,) * 2,
             accepts=(INT16,) * 2),  # the firmware takes any and clamps
        spec("E", "read the speeds last set (steps per second)", reply=(INT16,) * 2),
        spec("F", "switch the front LED (0 off, 1 on, 2 toggle)", "state", (LED_STATE,),
             toggle=(0, 2)),
        spec("L", "switch a ring LED (0..7; 8 all) off, on or toggle", "led,state",
             ((0, 8), LED_STATE), toggle=(1, 2), accepts=(INT16, LED_STATE)),  # any other: all
        spec("N", "read the eight proximity values (0..4095)", reply=(TWELVE_BIT,) * 8),
        spec("O", "read the eight ambient light values (0..4095)", reply=(TWELVE_BIT,) * 8),
        spec("P", "preset the step counters", "left,right", (INT16,) * 2),
        spec("Q", "read the step counters", reply=(INT32,) * 2),
        spec("S", "stop the motors and switch the ring LEDs off"),
        spec("V", "read the firmware version (and, on a second line, the hardware's)",
             text_fields=1, text_pattern=FREE_TEXT, extra_lines=1),
    )
}, error_letter="Z")
"""The e-puck1's and e-puck2's ASCII sercom commands that ExmoR uses or answers."""
