%YAML:1.0
image_width: 64
image_height: 48
K1: !!opencv-matrix
   rows:`3
   cols: 3
   dt: d
   data: [ 50., 0., 31.5, 0., 50., 23.5, 0., 0., 1. ]
D1: [ 0.01, -0.02, 0., 0., 0. ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 50., 0., 31.5, 0., 50., 23.5, 0., 0., 1. ]
D2: []
R: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
T: [ -0.12, 0., 0. ]
