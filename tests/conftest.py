"""Shared test set-up.

The maps the project uses (MovingAI and ROS maps) ship inside the package (``aahp/data``, see
:data:`aahp.random_maps.SHIPPED_DATA`); the tests read those copies, never anything beside the
repository. ``AAHP_DATA`` is cleared here so that a user's own data directory cannot stand in for
the shipped one: the tests check what an installed wheel has.
"""

from __future__ import annotations

import os

os.environ.pop("AAHP_DATA", None)
