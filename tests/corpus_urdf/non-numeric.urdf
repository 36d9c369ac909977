<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <!-- one joint -->
  <!-- from a to b -->
  <joint name="j1" type="continuous">
    <parent link="a"/>
    <child link="b"/>
    <origin rpy="0 pi/2 0"/>
  </joint>
</robot>
