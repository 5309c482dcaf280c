"""The stop signals a command has received, for the places that must not run on after one.

Python drops an exception raised by a signal handler where it cannot propagate (observed: inside
a Cython module's initialisation during a lazy ``import numpy.random``). The CLI's handler records
each signal here as well as raising, so that a long job can stop at its next boundary and the
command's exit status tells the truth.
"""

from __future__ import annotations

#: The stop signals received during the current command, in order.
received: list[int] = []


def raise_if_received() -> None:
    """Raises the first recorded stop signal as :class:`planar2t.hardware_cli.Interrupted`."""
    if received:
        from .hardware_cli import Interrupted

        raise Interrupted(received[0])
