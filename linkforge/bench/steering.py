"""How the benchmarks steer a policy along a course (no heavy imports: the CLI reads the default)."""

# The benchmark's steering: yaw rate = clip(gain x heading error, -1, 1) holds the course's heading.
# Training samples headings with legged_gym's gain 0.5 /s; at that gain a policy's small yaw-rate bias
# settles as a steady heading error (the course-types Bennett policy at iteration 200: 0.30 rad walking
# sideways on a plane, so 0.35 m/s off-course for 1 m/s along it, leaving the 16 m wide course). At
# 2 /s (a 0.5 s time constant) the same policy holds 0.09 rad. The commands stay in the trained range.
HEADING_GAIN = 2.0
