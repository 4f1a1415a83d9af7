id: grab-then-drop
title: "{{ c }} is followed by a drop of the same object in its mission"
description: >
  Every pick command (grab) is followed, later in the same mission, by a place
  command (drop) of the same object (graph search from the pick's step).
kind: structural
select: {scope: command, category: [pick]}
check: {name: followed-by, category: place, same_object: true}
severity: error
rationale: A vehicle that grabs an object and never drops it ends the plan still carrying it.
examples:
  - name: grab then drop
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
  - name: drops another object
    plan:
      vehicles: [{id: ugv, type: UGV}]
      missions:
        - vehicle: ugv
          commands:
            - {id: s, command: start}
            - {id: g, command: grab, params: {object: box}}
            - {id: d, command: drop, params: {object: crate}}
            - {id: e, command: stop}
    expect: violated
