"""The simulation harness: a pybullet world where the verified plan's GRAFCET drives the vehicles.

``scenario`` loads the world description, ``world`` builds it in pybullet,
``vehicles`` and ``planner`` move the vehicles, ``commands`` executes plan
commands and carries objects, ``mission`` interprets the plan's GRAFCET with
the reference semantics, ``harness`` runs the loop with the runtime guards,
``report`` and ``picture`` write the results.
"""
