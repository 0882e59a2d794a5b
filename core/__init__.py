"""Foundations shared by trees, skills and sim: units, located YAML, declared fields, poses.

Imports nothing else of the project and neither mujoco nor torch.
"""
