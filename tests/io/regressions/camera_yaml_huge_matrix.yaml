%YAML:1.0
---
image_wdiht: 640
image_heigh4: 480
camera_matrix: !!opencv-matrix
   rows:(3
   cols: 3
   dt: d
   data: [ 600., 5., 320., 0., 600., 240., 0., 0., 1. ]
distortfficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ 0.1, -0.2, 0., 0., 0. ]
