id: no-error
title: the GRAFCET never reaches an error (conflict or instability)
description: "AG !error: no sequence of events leads to a conflict of stored actions or an unstable evolution."
kind: ctl
select: {scope: plan}
formula: "AG !error"
assume: none
severity: error
rationale: An error state means the controller's behaviour is not defined by the GRAFCET.
examples:
  - name: a plan GRAFCET
    plan:
      vehicles: [{id: a, type: UGV}]
      missions:
        - {vehicle: a, commands: [{id: a1, command: start}, {id: a2, command: stop}]}
    expect: holds
