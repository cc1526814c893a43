"""exmor.maps stays below the behaviours and apart from the robot link."""

import subprocess
import sys


def test_the_maps_load_neither_the_link_nor_the_behaviours_nor_qt():
    probe = (
        "import sys, exmor.maps, exmor.maps.export, exmor.maps.scoring, exmor.maps.sink\n"
        "bad = sorted(m for m in sys.modules if m.startswith(('exmor.khepera', "
        "'exmor.behaviours', 'exmor.session', 'exmor.rules', 'PySide6')))\n"
        "print(','.join(bad))\n"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == ""
