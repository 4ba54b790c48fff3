# Teaching trace: TCP poses in the world (metres, seconds), one CSV per task.
version: 1
tasks:
  - part: die_holder
    samples: trace_die_holder.csv
    grasp_sample: 0
    release_sample: 243
  - part: guidepost_a
    samples: trace_guidepost_a.csv
    grasp_sample: 0
    release_sample: 396
  - part: guidepost_b
    samples: trace_guidepost_b.csv
    grasp_sample: 0
    release_sample: 342
  - part: punch_holder
    samples: trace_punch_holder.csv
    grasp_sample: 0
    release_sample: 450
  - part: punch
    samples: trace_punch.csv
    grasp_sample: 0
    release_sample: 522
  - part: metal_strip
    samples: trace_metal_strip.csv
    grasp_sample: 0
    release_sample: 675
