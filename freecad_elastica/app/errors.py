"""The exception the FreeCAD side raises for input a user can correct."""


class FitInputError(ValueError):
    """Unusable selection or geometry; the message is meant for the user.

    A ``ValueError`` like the engine's ``ElasticaError``, so callers can catch
    both with one clause.
    """


class RecomputeError(RuntimeError):
    """Raised by a feature's ``execute`` after it recorded why it cannot recompute.

    FreeCAD then marks the object Invalid (the error mark in the tree) and keeps
    the message as its status string; the feature's ``Status`` says the same.
    """
