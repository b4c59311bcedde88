"""Fuzz target: PGM/PNG/any Pillow image. Run through ``fuzz/run.py`` (``make fuzz``)."""

from _harness import main

if __name__ == "__main__":
    main("image")
