id: condition-reachable
title: "the condition '{{ c }} has finished' can become true (awaited by {{ waiters | join(', ') }})"
description: >
  For every condition variable of the plan, EF of it: some execution sets it,
  so the commands that wait for it are not blocked forever.
kind: ctl
select: {scope: condition}
formula: "EF {{ var | cond }}"
assume: none
severity: error
rationale: >
  A condition that can never be satisfied blocks every command that waits for
  it (the paper's EF of the takeOff condition).
examples:
  - name: handover condition
    plan:
      vehicles: [{id: a, type: UGV}, {id: b, type: UAV}]
      missions:
        - {vehicle: a, commands: [{id: a1, command: start}, {id: a2, command: stop}]}
        - {vehicle: b, commands: [{id: b1, command: takeOff, conditions: [a2]}, {id: b2, command: land}]}
    expect: holds
  - name: a condition behind a mutual wait
    plan:
      vehicles: [{id: a, type: UGV}, {id: b, type: UAV}]
      missions:
        - {vehicle: a, commands: [{id: a1, command: start, conditions: [b1]}, {id: a2, command: stop}]}
        - {vehicle: b, commands: [{id: b1, command: takeOff, conditions: [a1]}, {id: b2, command: land}]}
    expect: violated
