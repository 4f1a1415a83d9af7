id: dwyer.end-responds-to-begin
title: "once {{ a }} has finished, {{ b }} eventually finishes"
description: >
  Dwyer response, global scope: AG (P -> AF S) with P = done(begin) and
  S = done(end), for a begin command and a later end command of one mission,
  under the commands-finish assumption.
kind: ctl
select:
  scope: pair
  first: {category: [begin]}
  second: {category: [end]}
  relation: [second-after-first]
formula: |
  {% import "dwyer.jinja" as dw %}{{ dw.response_global(a | done, b | done) }}
assume: commands-finish
severity: warning
default: false
rationale: A started vehicle is eventually stopped or landed.
references: ["Dwyer, Avrunin, Corbett, ICSE 1999: response pattern"]
examples:
  - name: simple mission
    plan:
      vehicles: [{id: ugv, type: UGV}]
      missions:
        - {vehicle: ugv, commands: [{id: s, command: start}, {id: e, command: stop}]}
    expect: holds
  - name: the stop waits for a vehicle that waits for the stop
    plan:
      vehicles: [{id: ugv, type: UGV}, {id: uav, type: UAV}]
      missions:
        - {vehicle: ugv, commands: [{id: s, command: start}, {id: w, command: wait}, {id: e, command: stop, conditions: [l]}]}
        - {vehicle: uav, commands: [{id: t, command: takeOff}, {id: l, command: land, conditions: [e]}]}
    expect: violated
