id: no-shared-object
title: "{{ a }} ({{ va }}) and {{ b }} ({{ vb }}) never grab the same object at once"
description: >
  Two pick commands of different vehicles on the same object are never active
  at the same time: AG !(active(a) & active(b)).
kind: ctl
select:
  scope: pair
  first: {category: [pick]}
  second: {category: [pick]}
  relation: [different-vehicles, same-object]
formula: "AG !({{ a | active }} & {{ b | active }})"
assume: none
severity: error
rationale: Two vehicles grabbing one object at once pull it apart, or collide over it.
examples:
  - name: handover order
    plan:
      vehicles: [{id: ugv, type: UGV}, {id: uav, type: UAV}]
      missions:
        - {vehicle: ugv, commands: [{id: u1, command: start}, {id: u2, command: grab, params: {object: p}}, {id: u3, command: drop, params: {object: p}}]}
        - {vehicle: uav, commands: [{id: v1, command: takeOff, conditions: [u3]}, {id: v2, command: grab, params: {object: p}}]}
    expect: holds
  - name: both grab
    plan:
      vehicles: [{id: ugv, type: UGV}, {id: uav, type: UAV}]
      missions:
        - {vehicle: ugv, commands: [{id: u1, command: start}, {id: u2, command: grab, params: {object: p}}]}
        - {vehicle: uav, commands: [{id: v1, command: takeOff}, {id: v2, command: grab, params: {object: p}}]}
    expect: violated
