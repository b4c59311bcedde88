"""Fuzz target: plan JSON (Plan.from_json). Run through ``fuzz/run.py`` (``make fuzz``)."""

from _harness import main

if __name__ == "__main__":
    main("plan")
