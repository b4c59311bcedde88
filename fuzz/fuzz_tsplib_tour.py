"""Fuzz target: TSPLIB .tour and bestSolutions.txt. Run through ``fuzz/run.py`` (``make fuzz``)."""

from _harness import main

if __name__ == "__main__":
    main("tsplib_tour")
