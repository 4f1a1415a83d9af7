id: mission-begins
title: "mission of {{ v }} begins with a begin command"
description: >
  The first command of every mission is a begin command (start, takeOff):
  a vehicle is powered up, armed or lifted off before it is sent anywhere.
kind: structural
select: {scope: mission}
check: {name: first-command, category: begin}
severity: error
rationale: >
  A motion command sent to a vehicle that has not been started is refused by
  its autopilot or, worse, executed from an unknown state.
references: ["paper: structural property 'each mission begins with start/takeOff'"]
examples:
  - name: both missions begin
    plan:
      vehicles: [{id: ugv, type: UGV}, {id: uav, type: UAV}]
      missions:
        - {vehicle: ugv, commands: [{id: s, command: start}, {id: e, command: stop}]}
        - {vehicle: uav, commands: [{id: t, command: takeOff}, {id: l, command: land}]}
    expect: holds
  - name: a UGV that drives before it starts
    plan:
      vehicles: [{id: ugv, type: UGV}]
      missions:
        - vehicle: ugv
          commands:
            - {id: go, command: driveTo, params: {pos_x: 1.0, pos_y: 1.0, vel: 1.0}}
            - {id: s, command: start}
            - {id: e, command: stop}
    expect: violated
