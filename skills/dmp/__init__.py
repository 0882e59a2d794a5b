"""Dynamic movement primitives in numpy (003 sec. 3; reused by 000's DC-DMPs): a phase shared by
every degree of freedom, radial-basis forcing terms fitted by regression, phase stopping, signals
learnt along the phase, Cartesian poses with quaternions, demonstrations on disk."""
