# The handover hall with a second restricted area on the UAV's way to the target, ignored by its planner.
format: grafcet2smv/scenario@1
name: uav-detour
objects:
  - {id: package, position: [2.0, 3.0]}
target: {id: target, polygon: [[13.0, 5.0], [15.0, 5.0], [15.0, 7.0], [13.0, 7.0]], objects: [package]}
restricted_areas:
  - {id: mast, polygon: [[10.5, 3.8], [11.5, 3.8], [11.5, 5.2], [10.5, 5.2]]}
pylons: [pylons]
vehicles:
  - {id: ugv, start: [0.0, 0.0, 0.0]}
  - {id: uav, start: [12.0, 0.0, 0.0], max_speed: 3.0, ignore_areas: [mast]}
guards: {horizon: 2.0, buffer: 0.3, margin: 0.7}
timing: {max_time: 120.0}
