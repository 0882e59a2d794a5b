"""The tree engine: tree files to validated specs, specs to behaviours, the cell contract, ticking on
simulation time, observers."""
