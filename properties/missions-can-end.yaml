id: missions-can-end
title: all missions can always still end
description: "AG EF (every mission ended): from every reachable situation, all missions can still end."
kind: ctl
select: {scope: plan}
formula: "AG EF {{ vehicles | map('ended') | conj }}"
assume: none
severity: error
rationale: A situation from which some mission can no longer end is a deadlock.
examples:
  - name: independent missions
    plan:
      vehicles: [{id: a, type: UGV}, {id: b, type: UAV}]
      missions:
        - {vehicle: a, commands: [{id: a1, command: start}, {id: a2, command: stop}]}
        - {vehicle: b, commands: [{id: b1, command: takeOff}, {id: b2, command: land}]}
    expect: holds
  - name: waits for itself through another vehicle
    plan:
      vehicles: [{id: a, type: UGV}, {id: b, type: UAV}]
      missions:
        - {vehicle: a, commands: [{id: a1, command: start}, {id: a2, command: stop, conditions: [b2]}]}
        - {vehicle: b, commands: [{id: b1, command: takeOff}, {id: b2, command: land, conditions: [a2]}]}
    expect: violated
