id: dwyer.begin-precedes-motion
title: "{{ b }} does not start before {{ a }} has finished"
description: >
  Dwyer precedence, global scope: A[!P W S] with P = active(motion) and
  S = done(begin), for a begin command and a later motion command of the same
  mission. An example of instantiating the Dwyer macros of dwyer.jinja.
kind: ctl
select:
  scope: pair
  first: {category: [begin]}
  second: {category: [motion]}
  relation: [second-after-first]
formula: |
  {% import "dwyer.jinja" as dw %}{{ dw.precedence_global(b | active, a | done) }}
assume: none
severity: note
default: false
rationale: A vehicle moves only once it has been started.
references: ["Dwyer, Avrunin, Corbett, ICSE 1999: precedence pattern"]
examples:
  - name: start then drive
    plan:
      vehicles: [{id: ugv, type: UGV}]
      missions:
        - vehicle: ugv
          commands:
            - {id: s, command: start}
            - {id: go, command: driveTo, params: {pos_x: 1.0, pos_y: 1.0, vel: 1.0}}
            - {id: e, command: stop}
    expect: holds
