"""Whole-body controllers that turn the references of the planner and the MPC into joint commands."""
