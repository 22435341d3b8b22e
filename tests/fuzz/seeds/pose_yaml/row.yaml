rows: 1
cols: 6
data:
  - [0.1, -0.2, 0.3, 0, 0, 0]
