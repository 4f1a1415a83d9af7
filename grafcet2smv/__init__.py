"""grafcet2smv: verify mission plans of autonomous vehicles through GRAFCET models."""

__version__ = "0.1.0"
