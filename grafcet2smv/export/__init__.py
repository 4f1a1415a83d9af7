"""Return model exports (SMV, GAL, PNML) rendered through Jinja templates, with a back-map.

Import the exporters from their modules: ``export.smv.export_smv``,
``export.gal.export_gal``, ``export.pnml.export_pnml``.
"""
