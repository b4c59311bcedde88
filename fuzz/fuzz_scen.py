"""Fuzz target: MovingAI .scen (load_goals, both columns). Run through ``fuzz/run.py`` (``make fuzz``)."""

from _harness import main

if __name__ == "__main__":
    main("scen")
