"""Generators of this repository's pages: its results tables (tables), the configuration
reference (config_reference), the README's pictures (figures), the tube and goal frames
(tube_pixels) and the reproduction page (reproduction).

They sit beside docs/, which they write, and are not installed with the package: a wheel has no
docs/ to write into. Run them from the repository root, e.g. ``python -m docsgen.tables``.
"""
