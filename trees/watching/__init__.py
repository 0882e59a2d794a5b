"""Watching episodes: the live view in the terminal, films of a traced episode, Rerun recordings and
what they record."""
