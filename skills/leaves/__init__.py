"""The leaf families: what a tree file names under `skill:` and `condition:`."""
