# Spiral 9-room (Dr. Strategy paper): 3x3 rooms joined in a spiral, 18 goals (2 per room).
name: spiral_nine_rooms
type: rooms
start: {x: 2.5, y: 2.5, yaw_deg: 0}
episode_length: 1000        # steps; non-episodic: the boundary is recorded, the agent keeps going
evaluation: {step_limit: 1000, trials: 3}
success: {position_l1: 0.1} # |dx| + |dy| < 0.1 world units
rooms:
  grid: [3, 3]              # rows (along +y), cols (along +x); room = row * cols + col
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
  connections: [[0, 1], [0, 3], [1, 2], [2, 5], [3, 6], [4, 5], [6, 7], [7, 8]]
  room_styles:
    - floor: [217, 119, 119]   # room 0
      boxes: [[98, 151, 27], [15, 47, 100], [132, 18, 9], [99, 167, 0], [195, 41, 192], [233, 214, 34], [21, 176, 201], [187, 83, 18], [118, 233, 90]]
    - floor: [54, 102, 217]   # room 1
      boxes: [[26, 235, 201], [48, 5, 155], [207, 54, 244], [112, 40, 92], [113, 162, 2], [48, 78, 173], [48, 186, 92], [8, 104, 202], [254, 15, 116]]
    - floor: [163, 217, 87]   # room 2
      boxes: [[82, 78, 232], [184, 7, 44], [116, 72, 227], [29, 68, 100], [104, 0, 91], [97, 27, 114], [72, 234, 22], [97, 37, 15], [116, 63, 235]]
    - floor: [178, 98, 168]   # room 3
      boxes: [[255, 50, 74], [87, 189, 70], [157, 70, 50], [32, 54, 96], [248, 68, 211], [166, 41, 118], [27, 169, 188], [37, 171, 245], [47, 202, 209]]
    - floor: [45, 178, 156]   # room 4
      boxes: [[174, 251, 70], [16, 82, 91], [16, 93, 53], [15, 40, 99], [43, 81, 202], [25, 212, 46], [201, 92, 76], [165, 49, 75], [41, 89, 150]]
    - floor: [178, 129, 71]   # room 5
      boxes: [[65, 188, 47], [86, 217, 54], [211, 65, 36], [91, 222, 69], [114, 161, 52], [68, 51, 143], [11, 162, 11], [145, 48, 132], [8, 23, 164]]
    - floor: [160, 133, 242]   # room 6
      boxes: [[137, 177, 62], [198, 228, 18], [207, 223, 64], [11, 31, 146], [221, 186, 63], [85, 158, 41], [57, 242, 153], [246, 236, 98], [161, 1, 116]]
    - floor: [68, 242, 61]   # room 7
      boxes: [[126, 4, 40], [101, 13, 199], [41, 134, 146], [144, 187, 70], [32, 97, 7], [242, 30, 153], [185, 7, 118], [118, 20, 12], [54, 176, 24]]
    - floor: [242, 97, 146]   # room 8
      boxes: [[5, 191, 94], [69, 232, 77], [13, 148, 129], [191, 225, 42], [236, 242, 20], [77, 6, 90], [5, 26, 98], [98, 177, 52], [46, 218, 138]]
goals:
  - {name: room0_a, x: 7.00, y: 7.00}
  - {name: room0_b, x: 4.00, y: 10.00}
  - {name: room1_a, x: 22.00, y: 7.00}
  - {name: room1_b, x: 19.00, y: 10.00}
  - {name: room2_a, x: 37.00, y: 7.00}
  - {name: room2_b, x: 34.00, y: 10.00}
  - {name: room3_a, x: 7.00, y: 22.00}
  - {name: room3_b, x: 4.00, y: 25.00}
  - {name: room4_a, x: 22.00, y: 22.00}
  - {name: room4_b, x: 19.00, y: 25.00}
  - {name: room5_a, x: 37.00, y: 22.00}
  - {name: room5_b, x: 34.00, y: 25.00}
  - {name: room6_a, x: 7.00, y: 37.00}
  - {name: room6_b, x: 4.00, y: 40.00}
  - {name: room7_a, x: 22.00, y: 37.00}
  - {name: room7_b, x: 19.00, y: 40.00}
  - {name: room8_a, x: 37.00, y: 37.00}
  - {name: room8_b, x: 34.00, y: 40.00}
