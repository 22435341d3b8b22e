? htype: # h2dchdescriptionessboard
  inner_corners:e [eye dataset 9m