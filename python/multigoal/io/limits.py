"""The resource limits of the file parsers, in one place.

Every parser checks its input against these limits *before* it reads the input into memory, so a
small or hostile file cannot make it allocate gigabytes, recurse without bound or run for
minutes. Each limit that a legitimate file may exceed has a keyword option that raises it (named
in the comment of its field below and in the error message); the few fixed ones are properties
of the format (a ROS map YAML is flat, a MovingAI header line is short). The table in
``docs/limits.md`` lists them all with the errors they raise; a test checks that the two agree.

Numbers are chosen so that a file at every limit at once still loads in a few gigabytes of
memory at most: text formats parsed into Python objects (JSON, CSV) take about ten times their
size in memory, hence their lower byte limits.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["DEFAULT_LIMITS", "GiB", "KiB", "Limits", "MiB"]

KiB = 1 << 10
MiB = 1 << 20
GiB = 1 << 30


@dataclass(frozen=True)
class Limits:
    """Default limits of the parsers. ``max_cells`` of the maps lives in
    :data:`multigoal.grid.DEFAULT_MAX_CELLS` (it is shared with the Rust core)."""

    #: Bytes of a map file: MovingAI ``.map``, an image, ``.npy`` (option ``max_bytes``).
    map_bytes: int = 1 * GiB
    #: Bytes of a ROS ``map_server`` YAML file (option ``max_yaml_bytes``); real ones are ~200 bytes.
    yaml_bytes: int = 64 * KiB
    #: Nesting depth of mappings and sequences in a ROS map YAML (fixed: the format is one flat mapping).
    yaml_depth: int = 8
    #: Characters of a ROS map YAML's ``image`` field (fixed: a file name, PATH_MAX on Linux).
    yaml_image_chars: int = 4096
    #: Characters of a ROS map YAML's numeric field given as a string, such as ``5e-2`` (fixed).
    yaml_number_chars: int = 64
    #: Bytes of a MovingAI header line (fixed: ``type octile``, ``height 512``, ...).
    movingai_header_line_bytes: int = 4096
    #: Bytes of a goal file: CSV, TXT, JSON, MovingAI ``.scen`` (option ``max_bytes``).
    goal_bytes: int = 64 * MiB
    #: Goals in a goal file or in memory; problems in a ``.scen`` file (option ``max_goals``).
    goals: int = 1_000_000
    #: Nesting depth of arrays and objects in a goal JSON file (option ``max_depth``).
    goal_json_depth: int = 64
    #: Bytes of a TSPLIB file: ``.tsp``, ``.tour``, ``bestSolutions.txt`` (option ``max_bytes``).
    tsp_bytes: int = 256 * MiB
    #: Nodes (``DIMENSION``) of a TSPLIB instance or tour (option ``max_nodes``); pla85900 has 85,900.
    tsp_nodes: int = 1_000_000
    #: Digits of an integer in a TSPLIB file (fixed: Python refuses to convert longer ones quickly).
    tsp_int_digits: int = 18
    #: Bytes of a plan file (option ``max_bytes``); a path of 10^6 points is about 14 MB.
    plan_bytes: int = 256 * MiB
    #: Nesting depth of arrays and objects in a plan file (option ``max_depth``); plans use 7.
    plan_json_depth: int = 64


#: The limits every parser uses unless told otherwise.
DEFAULT_LIMITS = Limits()
