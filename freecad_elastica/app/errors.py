"""The exception the FreeCAD side raises for input a user can correct."""


class FitInputError(ValueError):
    """Unusable selection or geometry; the message is meant for the user.

    A ``ValueError`` like the engine's ``ElasticaError``, so callers can catch
    both with one clause.
    """
