# Backlit translucency: light from behind the head, seen through the attenuating tissue
# (Transmission layer), over a dim beauty pass. Laid out as Blender lays it out, the sunset
# HDR has its sun behind the head from this camera.
strata: 1
name: backlit
nodes:
  head: {type: Volume, path: /usr/share/mricron/templates/ch2.nii.gz}
  tf: {type: TransferFunction, opacity: [[0, 0], [0.12, 0], [0.2, 0.02], [0.45, 0.05], [1, 0.1]]}
  sky: {type: Environment, path: /usr/share/blender/datafiles/studiolights/world/sunset.exr}
  cam: {type: Camera, width: 512, height: 512, azimuth: 90, elevation: 0, distance: 2.1}
  skin: {type: Surfaces, iso: [40], kd: 0.7, ks: 0.1, shininess: 20, kt: 1, q: 4, ior: 1.2, color: [[0.92, 0.64, 0.52]]}
  hit: {type: FirstHit, volume: head, camera: cam, surfaces: skin}
  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 16, specular_samples: 16}
  glow: {type: Transmission, hit: hit, environment: sky, transfer: tf, primary: 16}
  comp:
    type: Composite
    background: environment
    environment: sky
    camera: cam
    layers:
      - {input: beauty.diffuse, gain: 0.4}
      - {input: glow, gain: [1.2, 0.7, 0.5]}
  out: {type: Output, image: comp, path: backlit.exr, png: backlit.png, exposure: -1, layers: [beauty.diffuse, glow, glow.attenuation]}
