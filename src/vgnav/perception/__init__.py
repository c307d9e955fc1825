"""The robot's perception: its landmark map, what is in sight of it, recognition, and pose fixes from landmarks."""
