name: 'quoted: name'
duration_s: .5
step_s: 1.e-2
seed: +3
initial_pose_ned: &pose {position_m: {x: 1, y: 2, z: 3}, orientation: {w: 1}}
vehicles:
  - name: a
    initial_pose_ned: *pose
  - {name: "b", vehicle_file: x.yaml}
