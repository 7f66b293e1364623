"""Surfaces cut by a blade (Brander et al. Fig. 9): a family of planar sections fitted with
one segmentation, piece i of every section the same blade (``sections``), and the blade
table with how each blade moves from section to section (``blades``)."""

from .sections import SectionsResult, rationalize_sections  # noqa: F401
