"""Exporters: one module per format, registered by name (see registry.py)."""
