"""The continuous elastica of Brander, Gravesen & Nørbjerg (2017) and its fit.

Model: :mod:`.elliptic` (with :mod:`.elliptic_landen`), :mod:`.elastica`,
:mod:`.circular_arc`; initializer: :mod:`.initializer` (with
:mod:`.initializer_phase`, :mod:`.degenerate`); the fit pipeline:
:mod:`.fit` (its stages in the modules it names).
"""
