"""Transformations between layers, each returning its result and a back-map."""
