format: grafcet2smv/scenario@1
name: perceived-under-uav
hall: {min: [-1.0, -1.0], max: [16.0, 8.0], height: 4.0}
objects:
  - {id: package, position: [2.0, 3.0], size: [0.3, 0.3, 0.2]}
target: {id: target, polygon: [[13.0, 5.0], [15.0, 5.0], [15.0, 7.0], [13.0, 7.0]], fenced: true, objects: [package]}
pylons: [pylons]
vehicles:
  - {id: ugv, start: [0.0, 0.0, 0.0], heading: 0.0, max_speed: 1.5, ignore_areas: [pylons]}
  - {id: uav, start: [12.0, 0.0, 0.0], max_speed: 3.0, cruise_altitude: 2.0}
guards: {horizon: 2.0, stale_after: 0.5, buffer: 0.4, margin: 0.8, replan_on_fault: true}
timing: {dt: 0.02, max_time: 50.0, grab_time: 1.0}
restricted_areas:
  # perceived while the UAV is already inside it, on its way to the target
  - {id: dust, polygon: [[7.5, 2.0], [11.0, 2.0], [11.0, 5.5], [7.5, 5.5]], appears_at: 41.0}
