id: mission-ends
title: "mission of {{ v }} ends with an end command"
description: The last command of every mission is an end command (stop, land).
kind: structural
select: {scope: mission}
check: {name: last-command, category: end}
severity: error
rationale: >
  A mission that does not end with stop or land leaves its vehicle running
  (or airborne) when the plan is over.
examples:
  - name: ends with land
    plan:
      vehicles: [{id: uav, type: UAV}]
      missions:
        - {vehicle: uav, commands: [{id: t, command: takeOff}, {id: l, command: land}]}
    expect: holds
  - name: a UAV left hovering
    plan:
      vehicles: [{id: uav, type: UAV}]
      missions:
        - vehicle: uav
          commands:
            - {id: t, command: takeOff}
            - {id: h, command: loiter}
    expect: violated
