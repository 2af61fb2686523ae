<?xml version="1.0"?>
<opencv_storage>
<camera_matrix type_id="opencv-matrix"><rows>3</rows><cols>3</cols><dt>d</dt>
<data>300. 0. 160. 0. 300. 120. 0. 0. 1.</data></camera_matrix>
<distortion_coefficients>0.1 -0.05 0. 0.</distortion_coefficients>
<image_width>320</image_width><image_height>240</image_height>
</opencv_storage>
