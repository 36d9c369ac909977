"""kinegen: Denavit-Hartenberg tables to simplified, verified kinematics code."""

__version__ = "0.1.0"
