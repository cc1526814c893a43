"""The window on a serial device, as with a Khepera on the desk: the twin served on a real
pseudo-terminal by `exmor twin --pty` (another process), reached through Connect's port."""

from __future__ import annotations

import pytest

from exmor.khepera.ports import connect
from exmor.session.session import State
from tests.conftest import twin_on_pty
from tests.gui.conftest import WAIT_MS, run_until

pytestmark = pytest.mark.gui


@pytest.fixture
def device():
    with twin_on_pty() as (_, path):
        yield path


def test_the_window_drives_a_robot_on_a_serial_device_and_stop_leaves_its_wheels_still(
        qtbot, window, host, device):
    assert host.connect_port(device, 38400)
    assert window.status.link.text().startswith(f"Khepera I on {device}")  # not a twin
    assert host.session.link.twin is None and window.map_view.world is None
    run_until(qtbot, host, 20)
    with qtbot.waitSignal(host.commanded, timeout=WAIT_MS):
        window.controls.stop.trigger()
    qtbot.waitUntil(lambda: host.session.state is State.FINISHED, timeout=WAIT_MS)
    assert host.session.result.ticks >= 20
    window.close()  # closes the port: now ask the robot itself
    with connect(device, baud=38400, timeout=2.0) as robot:
        assert robot.speed() == (0, 0)  # the last command the window sent was D,0,0
