"""The robot file: safe YAML with line numbers (yaml_source), kinegen's own
expression grammar for its values (values), name rules (names), and the
validated, frozen RobotSpec (load). Imports only errors and files."""

from .load import MAX_BITS, MAX_JOINTS, Joint, Parameter, RobotSpec, Transform, load

__all__ = ["MAX_BITS", "MAX_JOINTS", "Joint", "Parameter", "RobotSpec", "Transform", "load"]
