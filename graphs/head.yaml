# The default graph: the Colin27 MRI head (mricron-data) lit by Blender's forest HDR.
# Skin only (raw value 40); the beauty pass as diffuse and specular layers.
strata: 1
name: head
nodes:
  head: {type: Volume, path: /usr/share/mricron/templates/ch2.nii.gz}
  sky: {type: Environment, path: /usr/share/blender/datafiles/studiolights/world/forest.exr, rotate: -90}
  cam: {type: Camera, width: 512, height: 512, azimuth: 35, elevation: 2, distance: 2.1}
  skin: {type: Surfaces, iso: [40], kd: 0.85, ks: 0.15, shininess: 30, color: [[0.92, 0.64, 0.52]]}
  hit: {type: FirstHit, volume: head, camera: cam, surfaces: skin}
  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 64, specular_samples: 32}
  comp:
    type: Composite
    background: environment
    environment: sky
    camera: cam
    layers:
      - {input: beauty.diffuse}
      - {input: beauty.specular, gain: 0.8}
  out:
    type: Output
    image: comp
    path: head.exr
    png: head.png
    exposure: -1
    layers: [beauty.diffuse, beauty.specular, hit.depth, hit.normal]
