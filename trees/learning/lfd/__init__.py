"""Learning from a demonstration (003): recording demonstrations on a cell, the `pegbt demo` and
`pegbt learn ilc` commands."""
