"""Other tools' formats: BIF/XMLBIF networks out, ROS 2 bags in, LeRobot datasets out.

Each converter imports its optional dependency only when called, and says which extra
(``ros``, ``lerobot``) installs it when it is missing.
"""

from likeme.io.formats import BIF_FORMATS, NETWORK_FORMATS, export_network, network_text

__all__ = ["BIF_FORMATS", "NETWORK_FORMATS", "export_network", "network_text"]
