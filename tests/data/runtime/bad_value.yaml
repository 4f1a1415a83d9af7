format: grafcet2smv/scenario@1
vehicles:
  - id: ugv
    start: [0.0, 0.0, 0.0]
    max_speed: -1.0
