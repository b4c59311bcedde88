"""The atheris entry point shared by the ``fuzz_<target>.py`` scripts.

The multigoal package is imported under atheris' instrumentation, with the pure-Python library
modules that the target names (PyYAML for the ROS YAML, Pillow's plugins for images, numpy's
``.npy`` header reader), so that coverage feedback comes from their code as well; then libFuzzer
runs with the command-line options that ``run.py`` passes.
"""

from __future__ import annotations

import sys
from pathlib import Path

import atheris

sys.path.insert(0, str(Path(__file__).resolve().parent))


#: Library packages that do part of a target's parsing in Python, instrumented with multigoal
#: (whole packages: atheris instruments by top-level package; named here because they must be
#: known before ``targets`` imports them). numpy's ``.npy`` header reader is Python code.
_LIBRARIES = {"ros_yaml": ["yaml"], "image": ["PIL"], "npy": ["numpy"]}


def main(name: str) -> None:
    """Fuzz the target ``name`` of :data:`targets.TARGETS`."""
    with atheris.instrument_imports(include=["multigoal", "targets", *_LIBRARIES.get(name, [])]):
        import targets

        if name == "image":  # Pillow imports its format plugins on first use: import them now
            from PIL import Image

            Image.init()
    target = targets.TARGETS[name]

    def one_input(data: bytes) -> None:
        targets.run_input(target, data)

    atheris.Setup(sys.argv, one_input)
    atheris.Fuzz()
