# Direct constraints of the paper's pendulum assembly (Table 2's 1-cells).
version: 1
parts: [P1, P2, P3, P4, P5, P6, P7, P8, P9]
direct:
  - [workstation, P1]
  - [P1, P2]
  - [P1, P3]
  - [P1, P4]
  - [P1, P5]
  - [P1, P6]
  - [P2, P7]
  - [P3, P7]
  - [P6, P8]
  - [P4, P9]
  - [P5, P9]
  - [P7, P9]
  - [P8, P9]
