# Command vocabulary: which command names belong to which category.
# Patterns speak of categories; a command name not listed here is allowed in a
# plan and reported by `grafcet2smv verify` as a warning.
categories:
  begin: [start, takeOff]
  end: [stop, land]
  motion: [driveTo, flyTo, moveTo]
  pick: [grab]
  place: [drop]
  hold: [loiter, wait]
