"""The one exception type the engine raises for bad input."""


class ElasticaError(ValueError):
    """Raised with a message that names what is wrong with the input.

    A subclass of ``ValueError`` so that callers that only know the standard
    library can still catch it.
    """
