# One small room for the achiever learning test (test/agent/test_learning.cpp): eight goals
# 1.5 units (L1) around the start, 15 steps to reach them.
name: tiny_room
type: rooms
start: {x: 4.0, y: 4.0, yaw_deg: 0}
episode_length: 200
evaluation: {step_limit: 15, trials: 2}
success: {position_l1: 0.6}
rooms:
  grid: [1, 1]
  cell: 8.0
  room_size: 7.25
  door_width: 2.0
  box_size: 1.0
  agent_radius: 0.25
  view_size: 5.0
  turn_deg: 15.0
  move: 0.5
  floor_tile: 1.0
  floor_contrast: 0.15
  wall_color: [40, 40, 40]
  door_color: [140, 140, 140]
  connections: []
  room_styles:
    - floor: [217, 119, 119]
      boxes: [[216, 177, 13], [94, 164, 33], [9, 18, 105], [161, 36, 11], [121, 65, 163], [132, 76, 246], [93, 36, 70], [4, 115, 152], [72, 94, 22]]
goals:
  - {name: e, x: 5.5, y: 4.0}
  - {name: ne, x: 5.0, y: 5.0}
  - {name: n, x: 4.0, y: 5.5}
  - {name: nw, x: 3.0, y: 5.0}
  - {name: w, x: 2.5, y: 4.0}
  - {name: sw, x: 3.0, y: 3.0}
  - {name: s, x: 4.0, y: 2.5}
  - {name: se, x: 5.0, y: 3.0}
