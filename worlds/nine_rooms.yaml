# 9-room (Dr. Strategy paper): 3x3 rooms, 12 doors, 18 goals (2 per room).
name: nine_rooms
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
  connections: [[0, 1], [0, 3], [1, 2], [1, 4], [2, 5], [3, 4], [3, 6], [4, 5], [4, 7], [5, 8], [6, 7], [7, 8]]
  room_styles:
    - floor: [217, 119, 119]   # room 0
      boxes: [[99, 2, 28], [211, 114, 14], [55, 52, 190], [19, 54, 116], [51, 209, 143], [179, 4, 9], [28, 95, 73], [142, 49, 30], [8, 176, 55]]
    - floor: [54, 102, 217]   # room 1
      boxes: [[28, 70, 93], [66, 174, 60], [119, 16, 16], [211, 17, 141], [220, 21, 133], [2, 249, 32], [208, 202, 20], [32, 170, 138], [227, 45, 127]]
    - floor: [163, 217, 87]   # room 2
      boxes: [[11, 238, 39], [42, 242, 195], [60, 26, 126], [19, 117, 14], [240, 70, 164], [32, 206, 4], [38, 193, 197], [34, 76, 124], [5, 179, 193]]
    - floor: [178, 98, 168]   # room 3
      boxes: [[210, 103, 15], [213, 69, 149], [135, 60, 19], [70, 107, 5], [8, 113, 130], [119, 159, 8], [85, 58, 149], [100, 103, 13], [210, 82, 117]]
    - floor: [45, 178, 156]   # room 4
      boxes: [[224, 87, 67], [204, 196, 67], [97, 253, 146], [146, 138, 56], [11, 41, 108], [63, 164, 66], [152, 25, 239], [115, 11, 206], [62, 199, 176]]
    - floor: [178, 129, 71]   # room 5
      boxes: [[69, 163, 59], [186, 65, 156], [22, 113, 55], [190, 56, 88], [71, 182, 129], [95, 86, 36], [195, 190, 70], [2, 232, 244], [163, 50, 54]]
    - floor: [160, 133, 242]   # room 6
      boxes: [[111, 193, 32], [109, 15, 132], [17, 90, 56], [108, 43, 25], [57, 32, 106], [117, 125, 39], [30, 127, 141], [75, 100, 240], [161, 17, 49]]
    - floor: [68, 242, 61]   # room 7
      boxes: [[16, 92, 98], [23, 119, 72], [150, 90, 12], [6, 169, 190], [40, 151, 1], [106, 24, 13], [44, 201, 13], [157, 46, 35], [59, 187, 176]]
    - floor: [242, 97, 146]   # room 8
      boxes: [[151, 91, 43], [214, 79, 132], [134, 154, 26], [15, 155, 124], [103, 85, 36], [248, 36, 227], [96, 77, 199], [120, 19, 172], [48, 222, 73]]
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
