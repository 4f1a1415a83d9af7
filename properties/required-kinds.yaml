id: required-kinds
title: "mission of {{ v }} has a begin and an end command"
description: >
  Every mission contains the command kinds a mission needs: a begin command and
  an end command, anywhere on its path (graph search from its initial step).
kind: structural
select: {scope: mission}
check: {name: contains, categories: [begin, end]}
severity: warning
rationale: A mission without a begin or an end command is incomplete, wherever its commands are.
examples:
  - name: complete
    plan:
      vehicles: [{id: ugv, type: UGV}]
      missions:
        - {vehicle: ugv, commands: [{id: s, command: start}, {id: e, command: stop}]}
    expect: holds
  - name: no end command at all
    plan:
      vehicles: [{id: ugv, type: UGV}]
      missions:
        - {vehicle: ugv, commands: [{id: s, command: start}, {id: w, command: wait}]}
    expect: violated
