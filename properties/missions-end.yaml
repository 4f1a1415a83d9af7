id: missions-end
title: all missions eventually end (when every command finishes)
description: >
  AF (every mission ended) under the assumption that every command eventually
  finishes (commands-finish fairness).
kind: ctl
select: {scope: plan}
formula: "AF {{ vehicles | map('ended') | conj }}"
assume: commands-finish
severity: error
rationale: >
  If every vehicle does what it is told, the plan must come to an end; if it
  cannot, some vehicle waits forever.
examples:
  - name: a chain of conditions
    plan:
      vehicles: [{id: a, type: UGV}, {id: b, type: UAV}]
      missions:
        - {vehicle: a, commands: [{id: a1, command: start}, {id: a2, command: stop}]}
        - {vehicle: b, commands: [{id: b1, command: takeOff, conditions: [a1]}, {id: b2, command: land, conditions: [a2]}]}
    expect: holds
  - name: waits for a later command of its own mission
    plan:
      vehicles: [{id: a, type: UGV}]
      missions:
        - {vehicle: a, commands: [{id: a1, command: start, conditions: [a2]}, {id: a2, command: stop}]}
    expect: violated
