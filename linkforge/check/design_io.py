"""The checks read a build's design.json through linkforge.design.io (the design layer owns the format)."""

from linkforge.design.io import DesignFileError, check_design_dict, design_from_dict, design_schema, load_design

__all__ = ["DesignFileError", "check_design_dict", "design_from_dict", "design_schema", "load_design"]
