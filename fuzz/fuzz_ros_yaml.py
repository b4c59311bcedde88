"""Fuzz target: ROS map_server YAML (the image it names is a fixed small PGM).
Run through ``fuzz/run.py`` (``make fuzz``)."""

from _harness import main

if __name__ == "__main__":
    main("ros_yaml")
