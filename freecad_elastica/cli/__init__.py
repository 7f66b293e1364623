"""Command-line interface: ``python -m freecad_elastica {fit,demo,design} ...``."""
