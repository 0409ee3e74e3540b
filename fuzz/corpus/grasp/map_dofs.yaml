hand: barrett_bh8_280
palm:
  position: [0.0, 0.0, 0.25]
  orientation_xyzw: [1, 0, 0, 0]
dofs: {spread: 0.5, f1: 0.0}
