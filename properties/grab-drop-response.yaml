id: grab-drop-response
title: "once {{ a }} has started, {{ b }} eventually finishes"
description: >
  Each pick is eventually followed by the place of the same object in the same
  mission: AG ((active(pick) | done(pick)) -> AF done(place)) under fairness.
  The premise says active-or-done because a command's step can be passed
  within one event without ever being active in a stable situation.
kind: ctl
select:
  scope: pair
  first: {category: [pick]}
  second: {category: [place]}
  relation: [second-after-first, same-object]
formula: "AG (({{ a | active }} | {{ a | done }}) -> AF {{ b | done }})"
assume: commands-finish
severity: error
rationale: An object that is picked up must be put down, also when other vehicles make this vehicle wait.
examples:
  - name: handover
    plan:
      vehicles: [{id: ugv, type: UGV}]
      missions:
        - vehicle: ugv
          commands:
            - {id: s, command: start}
            - {id: g, command: grab, params: {object: box}}
            - {id: d, command: drop, params: {object: box}}
            - {id: e, command: stop}
    expect: holds
  - name: the drop waits for a command that never comes
    plan:
      vehicles: [{id: ugv, type: UGV}, {id: uav, type: UAV}]
      missions:
        - vehicle: ugv
          commands:
            - {id: s, command: start}
            - {id: g, command: grab, params: {object: box}}
            - {id: d, command: drop, params: {object: box}, conditions: [l]}
            - {id: e, command: stop}
        - vehicle: uav
          commands:
            - {id: t, command: takeOff, conditions: [e]}
            - {id: l, command: land}
    expect: violated
