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


def with_defaults(defaults, given):
    """``defaults`` updated by ``given`` (a new dict); FitInputError naming unknown keys."""
    unknown = sorted(set(given) - set(defaults))
    if unknown:
        raise FitInputError("unknown option(s) %s; known: %s"
                            % (", ".join(unknown), ", ".join(sorted(defaults))))
    opts = dict(defaults)
    opts.update(given)
    return opts


class StatelessProxy:
    """A feature proxy whose state lives in its object's properties: nothing is saved with
    the document (both spellings, FreeCAD 0.20's __getstate__ and 1.0's dumps); on
    restore ``forget()`` clears what the proxy kept in memory."""

    def forget(self):
        """Drop in-memory results (overridden by each feature)."""

    def __getstate__(self):
        return None

    def __setstate__(self, state):
        self.forget()

    def dumps(self):
        return None

    def loads(self, state):
        self.__setstate__(state)
