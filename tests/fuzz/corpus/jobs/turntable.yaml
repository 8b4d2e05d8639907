strata-jobs: 1
graphs: [h.yaml]
turntable: {views: 36, degrees: 180, camera: cam}
size: 64x64
