# Four rooms: a 2x2 grid of the paper's rooms, 2 goals per room (the small default world for CPU training).
name: four_rooms
type: rooms
start: {x: 2.5, y: 2.5, yaw_deg: 0}
episode_length: 1000        # steps; non-episodic: the boundary is recorded, the agent keeps going
evaluation: {step_limit: 1000, trials: 3}
success: {position_l1: 0.1} # |dx| + |dy| < 0.1 world units
rooms:
  grid: [2, 2]              # rows (along +y), cols (along +x); room = row * cols + col
  cell: 15.0                  # grid pitch
  room_size: 14.25            # interior; 0.75 of wall between rooms
  door_width: 5.0             # centred on the shared wall
  box_size: 2.0               # 9 visual boxes per room on a 3x3 grid (the official 2 units), no collision
  agent_radius: 0.25
  view_size: 5.0              # top-down window around the agent, world-aligned
  turn_deg: 15.0              # turn per step at |a[1]| = 1, then move a[0] forward
  move: 1.0
  floor_tile: 1.0             # checker tiles on the floors
  floor_contrast: 0.15
  wall_color: [40, 40, 40]
  door_color: [140, 140, 140]
  connections: [[0, 1], [0, 2], [1, 3], [2, 3]]
  room_styles:
    - floor: [217, 119, 119]   # room 0
      boxes: [[216, 177, 13], [94, 164, 33], [9, 18, 105], [161, 36, 11], [121, 65, 163], [132, 76, 246], [93, 36, 70], [4, 115, 152], [72, 94, 22]]
    - floor: [54, 102, 217]   # room 1
      boxes: [[128, 171, 39], [91, 126, 39], [26, 93, 77], [196, 35, 192], [205, 232, 1], [209, 167, 56], [46, 4, 159], [137, 18, 140], [11, 115, 230]]
    - floor: [163, 217, 87]   # room 2
      boxes: [[16, 92, 95], [92, 158, 13], [199, 206, 37], [46, 41, 162], [16, 168, 176], [19, 94, 46], [252, 88, 30], [28, 68, 117], [2, 214, 217]]
    - floor: [178, 98, 168]   # room 3
      boxes: [[7, 99, 128], [4, 170, 185], [53, 180, 149], [219, 87, 121], [196, 10, 212], [161, 35, 182], [88, 233, 169], [55, 124, 173], [38, 147, 137]]
goals:
  - {name: room0_a, x: 7.00, y: 7.00}
  - {name: room0_b, x: 4.00, y: 10.00}
  - {name: room1_a, x: 22.00, y: 7.00}
  - {name: room1_b, x: 19.00, y: 10.00}
  - {name: room2_a, x: 7.00, y: 22.00}
  - {name: room2_b, x: 4.00, y: 25.00}
  - {name: room3_a, x: 22.00, y: 22.00}
  - {name: room3_b, x: 19.00, y: 25.00}
