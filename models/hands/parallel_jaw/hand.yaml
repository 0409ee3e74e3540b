# A parallel-jaw gripper: one closing DOF, a 12-cell pad on each jaw. Same format as
# ../barrett_bh8_280/hand.yaml; no `eigengrasps`, so there is one per DOF around the
# defaults. Metres.
name: parallel_jaw
urdf: parallel_jaw.urdf
palm_link: palm
approach_direction: [0, 0, 1]
dofs:
  - {name: grip, joint: left_jaw_joint, role: close, default: 0.0}
tactile_pads:
  - name: left
    link: left_jaw
    normal: [1, 0, 0]      # the inner face, toward the other jaw
    u_axis: [0, 0, 1]      # rows from the palm upward
    v_axis: [0, 1, 0]
    height: 0.005
    depth: 0.002
    num_cells: 12
    v: {count: 3, pitch: 0.009, width: 0.008}
    rows:
      - {u: [0.012, 0.022]}
      - {u: [0.0245, 0.0345]}
      - {u: [0.037, 0.047]}
      - {u: [0.0495, 0.0595]}
  - name: right
    link: right_jaw
    normal: [1, 0, 0]
    u_axis: [0, 0, 1]
    v_axis: [0, 1, 0]
    height: 0.005
    depth: 0.002
    num_cells: 12
    v: {count: 3, pitch: 0.009, width: 0.008}
    rows:
      - {u: [0.012, 0.022]}
      - {u: [0.0245, 0.0345]}
      - {u: [0.037, 0.047]}
      - {u: [0.0495, 0.0595]}
virtual_contacts:
  - {link: palm, point: [0, 0, 0], normal: [0, 0, 1]}
  - {link: left_jaw, point: [0.005, 0, 0.025], normal: [1, 0, 0]}
  - {link: left_jaw, point: [0.005, 0, 0.05], normal: [1, 0, 0]}
  - {link: right_jaw, point: [0.005, 0, 0.025], normal: [1, 0, 0]}
  - {link: right_jaw, point: [0.005, 0, 0.05], normal: [1, 0, 0]}
