id: no-shared-place
title: "{{ a }} ({{ va }}) and {{ b }} ({{ vb }}) are never at or under way to the same place at once"
description: >
  Two commands of different vehicles at the same place (closer than the plan's
  safety_distance in x/y, or at the same x/y) are never active at the same
  time: AG !(active(a) & active(b)). The place of a motion command is its
  target; that of a grab, drop, loiter or wait is where the vehicle's last
  motion command took it.
kind: ctl
select:
  scope: pair
  first: {category: [motion, pick, place, hold]}
  second: {category: [motion, pick, place, hold]}
  relation: [different-vehicles, same-place]
formula: "AG !({{ a | active }} & {{ b | active }})"
assume: none
severity: error
rationale: >
  Two vehicles heading for the same place at once can collide there (the
  paper's AG !(step & step) for the handover position). Altitude is ignored:
  a UAV at (8, 3, 2) is over a UGV at (8, 3).
examples:
  - name: guarded by a condition
    plan:
      safety_distance: 0.5
      vehicles: [{id: ugv, type: UGV}, {id: uav, type: UAV}]
      missions:
        - vehicle: ugv
          commands:
            - {id: u1, command: start}
            - {id: u2, command: driveTo, params: {pos_x: 8.0, pos_y: 3.0, vel: 1.0}}
            - {id: u3, command: stop}
        - vehicle: uav
          commands:
            - {id: v1, command: takeOff, conditions: [u2]}
            - {id: v2, command: flyTo, params: {pos_x: 8.0, pos_y: 3.2, pos_z: 2.0, vel: 1.0}}
            - {id: v3, command: land}
    expect: holds
  - name: unguarded
    plan:
      safety_distance: 0.5
      vehicles: [{id: ugv, type: UGV}, {id: uav, type: UAV}]
      missions:
        - vehicle: ugv
          commands:
            - {id: u1, command: start}
            - {id: u2, command: driveTo, params: {pos_x: 8.0, pos_y: 3.0, vel: 1.0}}
            - {id: u3, command: stop}
        - vehicle: uav
          commands:
            - {id: v1, command: takeOff}
            - {id: v2, command: flyTo, params: {pos_x: 8.0, pos_y: 3.2, pos_z: 2.0, vel: 1.0}}
            - {id: v3, command: land}
    expect: violated
