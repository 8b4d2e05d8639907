# The job of ../shared/peers/vtk_peer.py --mode iso, done by strata: the first hit of iso 40 on
# Colin27 (ch2.nii.gz), ray step 1 voxel, headlight Phong (ambient 0.2, diffuse 0.8, specular
# 0.3, power 20), the same view: ResetCamera's distance for the bounding sphere, Zoom 1.35 of a
# 30° view angle, azimuth 30 from the front (VTK turns the other way: -30 here), elevation 15.
# `strata bench --orbit -2` turns it
# 2° before each timed frame, as the VTK script does.
strata: 1
name: peer_iso
nodes:
  head: {type: Volume, path: /usr/share/mricron/templates/ch2.nii.gz}
  cam: {type: Camera, width: 512, height: 512, azimuth: -30, elevation: 15, distance: 2.98, fov: 22.2}
  skin: {type: Surfaces, iso: [40], color: [[0.92, 0.72, 0.62]]}
  hit: {type: FirstHit, volume: head, camera: cam, surfaces: skin, step: 1}
  shade: {type: Shade, hit: hit}
  out: {type: Output, image: shade, path: peer_iso.exr, png: peer_iso.png}
