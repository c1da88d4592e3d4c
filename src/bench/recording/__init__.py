"""Rerun recordings of a comparison and reading them back (``bench record``, ``bench inspect``).

``trajectory`` the motions recorded, ``scene`` the 3D scene, ``recorder`` writes a recording (and
``seal`` seals it), ``inspection`` reads one back without a viewer: ``seal`` and ``structure`` check
its bytes in Python first, ``decoding`` runs Rerun's decoder in a child process. Imports:
``bench.spec``, ``bench.engine``, ``bench.validation``, ``bench.outputs``.
"""
