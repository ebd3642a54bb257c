"""Floor 5, figures (:mod:`.plotting`; matplotlib is the optional extra ``aahp[plot]``). It reads
the records of the floors below and is imported by none of them; the floors are listed in
:mod:`aahp._layout`."""
