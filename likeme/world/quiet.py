"""MuJoCo's warnings kept off the terminal and out of the working folder.

By default MuJoCo prints each warning (``WARNING: Nan, Inf or huge value in QACC ...``)
and appends it to ``MUJOCO_LOG.TXT`` in the current folder. The simulator already counts
every warning in ``MjData.warning`` and reports the trial as ``unstable``
(``likeme.world.motion``), so the text is redundant: ``quiet_mujoco()`` installs a
handler that drops it. It runs when a scene is built, never at import.
"""

from __future__ import annotations

import mujoco

__all__ = ["quiet_mujoco"]


def _drop(_message: str) -> None:
    """MuJoCo's warning text: counted in MjData.warning already, so dropped."""


def quiet_mujoco() -> None:
    """Install the dropping warning handler (idempotent)."""
    if mujoco.get_mju_user_warning() is not _drop:
        mujoco.set_mju_user_warning(_drop)
