<?xml version="1.0"?>
<root>
  <!-- two models, one camera -->
  <camera>
    <name>Camera</name>
    <image_width>640</image_width>
    <image_height>480</image_height>
    <model>
      <type>perspectiveProjWithoutDistortion</type>
      <px>600</px> <py>601</py> <u0>320</u0> <v0>240</v0>
    </model>
    <model>
      <type>perspectiveProjWithDistortion</type>
      <px>600</px><py>601</py><u0>320</u0><v0>240</v0><kud>0.1</kud><kdu>-0.1</kdu>
    </model>
  </camera>
</root>
