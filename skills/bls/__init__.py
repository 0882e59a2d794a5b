"""002 sec. 3: the pose adjustment delta from the contact wrench (eq. 1-2) and the broad learning
system that predicts it (eq. 3-7), with its data-incremental learning (eq. 8-10). numpy only:
no maintained Python BLS package exists."""
