"""CTL: the formula syntax (no model knowledge), its parser, and atom resolution."""
