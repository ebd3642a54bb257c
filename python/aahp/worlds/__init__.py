"""Floor 1, what the robot is in and what it must do: shapes and worlds (:mod:`.world`), map
files (:mod:`.maps`), A* on occupancy grids (:mod:`.grid`), movers on routes (:mod:`.dynamic`),
people who react (:mod:`.crowd`) and the scenario (:mod:`.scenario`). It imports only the core
(``aahp._aahp``); the floors are listed in :mod:`aahp._layout`."""
