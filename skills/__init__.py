"""Behaviour: BT leaves, the controllers they wrap, learned models, and the Robot protocol."""
