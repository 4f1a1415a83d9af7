"""Runtime fault prevention: SWRL-syntax geofence rules run by an in-process rule engine.

``parser`` reads rules in Protégé's human-readable SWRL syntax into the AST of
``syntax``; ``engine`` compiles them once and forward-chains over the per-tick
knowledge base of ``kb`` built by ``facts``; ``guard`` adds the fail-safe and the
notifications of ``notify``; ``owl`` cross-checks the engine against Pellet.
"""
