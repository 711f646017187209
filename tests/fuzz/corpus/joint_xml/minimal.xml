<?xml version="1.0"?>
<rameno-joints version="1" name="m" limits="on">
  <joint name="r_shoulder" sequence="yzx">
    <dof axis="x" lower-deg="-90" upper-deg="90"/>
  </joint>
</rameno-joints>
