repos:
  - repo: https://github.com/grafcet2smv/grafcet2smv
    rev: main
    hooks:
      - id: grafcet2smv-verify
