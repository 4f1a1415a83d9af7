"""GRAFCET (IEC 60848) models: expressions, the model, validation, evolution semantics."""
