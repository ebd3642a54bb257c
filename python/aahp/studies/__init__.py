"""Floor 4, many episodes: seeded random worlds (:mod:`.random_maps`, :mod:`.dynamic_worlds`,
:mod:`.crowd_worlds`), sweeps over them (:mod:`.sweep`), the paper's claims (:mod:`.claims`) and
tables (:mod:`.report`). It runs episodes through :mod:`aahp.sim`; the floors are listed in
:mod:`aahp._layout`."""
