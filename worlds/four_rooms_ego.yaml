# four_rooms seen as a robot's own downward camera sees it: the top-down view turns with the
# agent, its heading always up in the image, so that a move forward always shifts the view the
# same way. The paper's view (and four_rooms) is world-aligned: there the heading shows only
# through how the view moves. Same rooms, goals and success rule as four_rooms; this variant is
# for measuring what a heading-aligned view changes (README, "Worlds"), never for comparing with
# the paper's numbers.
base: four_rooms
name: four_rooms_ego
rooms:
  view_turns: true
