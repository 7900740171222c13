"""Whole-body dynamics of a planned motion: centroidal momentum and the whole-body ZMP."""
