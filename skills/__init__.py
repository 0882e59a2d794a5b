"""Behaviour: BT leaves by family, the controllers they wrap, learned models, the capability
protocols a cell provides, and the registry tree files name leaves through."""
