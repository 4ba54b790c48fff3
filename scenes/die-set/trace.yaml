# Teaching trace: TCP poses in the world (metres, seconds), one CSV per task.
version: 1
tasks:
  - part: die_holder
    samples: trace_die_holder.csv
    samples_bytes: 38471
    samples_fnv1a: "ed991a6856138dd6"
    grasp_sample: 0
    release_sample: 243
  - part: guidepost_a
    samples: trace_guidepost_a.csv
    samples_bytes: 61692
    samples_fnv1a: "0ac4290b38e28df6"
    grasp_sample: 0
    release_sample: 396
  - part: guidepost_b
    samples: trace_guidepost_b.csv
    samples_bytes: 52638
    samples_fnv1a: "c9cbfaed532590c1"
    grasp_sample: 0
    release_sample: 342
  - part: punch_holder
    samples: trace_punch_holder.csv
    samples_bytes: 67374
    samples_fnv1a: "02c42216d5748a8c"
    grasp_sample: 0
    release_sample: 450
  - part: punch
    samples: trace_punch.csv
    samples_bytes: 75933
    samples_fnv1a: "a95ee79c6546c352"
    grasp_sample: 0
    release_sample: 522
  - part: metal_strip
    samples: trace_metal_strip.csv
    samples_bytes: 109903
    samples_fnv1a: "4d54b78e2d1f1153"
    grasp_sample: 0
    release_sample: 675
