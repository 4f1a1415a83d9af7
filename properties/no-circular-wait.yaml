id: no-circular-wait
title: no circular wait between commands
description: >
  The happens-before graph of the plan (command order within missions plus
  condition edges) has no cycle. A cycle is a deadlock: the commands on it, and
  every command after them, never start. The report names the cycle.
kind: static
select: {scope: plan}
analysis: deadlock
severity: error
rationale: >
  Two vehicles that each wait for the other (directly or through a chain of
  conditions) wait forever; the plan cannot be carried out.
examples:
  - name: one-way condition
    plan:
      vehicles: [{id: a, type: UGV}, {id: b, type: UAV}]
      missions:
        - {vehicle: a, commands: [{id: a1, command: start}, {id: a2, command: stop}]}
        - {vehicle: b, commands: [{id: b1, command: takeOff, conditions: [a1]}, {id: b2, command: land}]}
    expect: holds
  - name: mutual wait
    plan:
      vehicles: [{id: a, type: UGV}, {id: b, type: UAV}]
      missions:
        - {vehicle: a, commands: [{id: a1, command: start}, {id: a2, command: stop, conditions: [b2]}]}
        - {vehicle: b, commands: [{id: b1, command: takeOff}, {id: b2, command: land, conditions: [a2]}]}
    expect: violated
