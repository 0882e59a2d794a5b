"""The contact-state classifier of 004 (sec. 3.2-3.3, Table 1, Fig. 3): F/T windows of 25 x 6
samples -> 12 tilt-direction classes -> the torque set-points of Table 4. A tree runs a trained
model from its .npz file with numpy alone (`classifier`); torch is imported only to train one and
to check the numpy forward pass against it (`networks`, inside its functions)."""
