"""The set-ups a case can name in ``[setup] kind``: an explicit registry, no naming magic.

To add one: write a module with a params model (``kind: Literal["<name>"]``), ``make_initial``,
``summarize`` and ``plot``, build its :class:`~throughflow.setups.base.Setup`, and list it here.
"""

from throughflow.setups import (
    acoustic_wave,
    cylinder,
    nozzle,
    periodic_box,
    pulse_1d,
    shear_wave,
    shock_tube,
)
from throughflow.setups.base import InitialState, Setup

SETUPS: dict[str, Setup] = {
    "shock_tube": shock_tube.SETUP,
    "periodic_box": periodic_box.SETUP,
    "acoustic_wave": acoustic_wave.SETUP,
    "shear_wave": shear_wave.SETUP,
    "pulse_1d": pulse_1d.SETUP,
    "nozzle": nozzle.SETUP,
    "cylinder": cylinder.SETUP,
}

__all__ = ["SETUPS", "InitialState", "Setup"]
