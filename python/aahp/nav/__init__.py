"""Floor 2, the robot side: AHP (:mod:`.ahp`), the planners (:mod:`.planners`), the wrappers of the
core's perception and re-planning (:mod:`.tracking`, :mod:`.replan`), the :mod:`.navigator` (one
call per control tick) and its one-scan view (:mod:`.local`). It imports :mod:`aahp.worlds` and
the core, never the loop above it; the floors are listed in :mod:`aahp._layout`."""
