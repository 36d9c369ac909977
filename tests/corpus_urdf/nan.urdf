<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <!-- one joint -->
  <!-- from a to b -->
  <joint name="j1" type="continuous">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0 nan 0"/>
  </joint>
</robot>
