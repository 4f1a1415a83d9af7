# The UGV's position is lost for 1.5 s while it drives to the package: the fail-safe must hold it.
format: grafcet2smv/scenario@1
name: dropout
objects:
  - {id: package, position: [2.0, 3.0]}
target: {id: target, polygon: [[13.0, 5.0], [15.0, 5.0], [15.0, 7.0], [13.0, 7.0]], objects: [package]}
vehicles:
  - {id: ugv, start: [0.0, 0.0, 0.0], ignore_areas: [pylons]}
  - {id: uav, start: [12.0, 0.0, 0.0]}
guards: {horizon: 2.0, buffer: 0.4, margin: 0.8}
sensor_faults:
  - {vehicle: ugv, kind: missing, start: 1.0, duration: 1.5}
  - {vehicle: ugv, kind: stale, start: 3.0, duration: 1.0}
timing: {max_time: 120.0}
