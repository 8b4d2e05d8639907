strata-jobs: 2
graphs: h.yaml
vary: {a: [], size: [0x0], frames: [-1]}
turntable: {views: 0}
