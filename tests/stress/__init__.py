"""Property tests at volume: random maps, goals and options through the public API, every plan
checked by the project's checker and by an independent brute-force oracle.

``maps`` makes the maps, ``oracle`` judges plans and paths, ``instances`` draws and runs one
instance, ``mutations`` breaks requests that must be refused, ``shrink`` minimises a violation,
``run.py`` runs many in parallel worker processes and writes reproducers.
"""
