# four_rooms with the agent drawn: a white dart at the centre of every view points along the
# heading, so one frame shows which way a move will go. The paper's view (and four_rooms) does
# not draw the agent; this variant is for measuring what a visible heading changes (README,
# "Worlds"), never for comparing with the paper's numbers.
base: four_rooms
name: four_rooms_marked
rooms:
  agent_marker: 1.2
