# Teaching trace: TCP poses in the world (metres, seconds), one CSV per task.
version: 1
tasks:
  - part: base_plate
    samples: trace_base_plate.csv
    grasp_sample: 0
    release_sample: 243
  - part: pillar_left
    samples: trace_pillar_left.csv
    grasp_sample: 0
    release_sample: 405
  - part: pillar_right
    samples: trace_pillar_right.csv
    grasp_sample: 0
    release_sample: 369
  - part: post_left
    samples: trace_post_left.csv
    grasp_sample: 0
    release_sample: 423
  - part: post_right
    samples: trace_post_right.csv
    grasp_sample: 0
    release_sample: 378
  - part: pivot_post
    samples: trace_pivot_post.csv
    grasp_sample: 0
    release_sample: 324
  - part: crossbar
    samples: trace_crossbar.csv
    grasp_sample: 0
    release_sample: 441
  - part: pendulum
    samples: trace_pendulum.csv
    grasp_sample: 0
    release_sample: 243
  - part: cover
    samples: trace_cover.csv
    grasp_sample: 0
    release_sample: 378
