"""The contact-state classifier of 004 (sec. 3.2-3.3, Table 1, Fig. 3): F/T windows of 25 x 6
samples -> 12 tilt-direction classes -> the torque set-points of Table 4. torch is imported
lazily, inside the functions that need it, so that `pegbt validate` never loads it."""
