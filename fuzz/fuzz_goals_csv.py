"""Fuzz target: goal CSV. Run through ``fuzz/run.py`` (``make fuzz``)."""

from _harness import main

if __name__ == "__main__":
    main("goals_csv")
