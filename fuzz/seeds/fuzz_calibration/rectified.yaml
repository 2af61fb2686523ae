%YAML:1.0
fx: 225.0
fy: 225.0
cx: 159.5
cy: 119.5
baseline: 0.12
image_width: 320
image_height: 240
