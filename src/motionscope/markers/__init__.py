"""Marker data: labelled marker trajectories (C3D, TRC, Qualisys TSV, plain tables) and the
body derived from them (joint centres, roles, orientations), as an ordinary ``Motion``."""
