# Direct constraints of the paper's die-set (Table 1's 1-cells), parts in taught order.
version: 1
parts: [P1, P2, P3, P4, P5, P6]
direct:
  - [workstation, P1]
  - [P1, P2]
  - [P1, P3]
  - [P1, P6]
  - [P2, P4]
  - [P3, P4]
  - [P4, P5]
