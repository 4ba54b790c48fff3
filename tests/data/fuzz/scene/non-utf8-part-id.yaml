version: 1
workstation:
  table: {size: [1, 1, 0.05]}
parts:
  - id: "Ã("
    mesh: meshes/punch.stl
    start_pose: {position: [0, 0, 0]}
