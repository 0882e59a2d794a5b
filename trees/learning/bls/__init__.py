"""002's adjustment model: the initial training data from the cell (sec. 4.2.1: 16 collection
points), the broad learning system fitted on them, and the shipped artefact."""
