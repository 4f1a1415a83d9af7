"""The command line: one module per command, registered explicitly in ``main``."""
