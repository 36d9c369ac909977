<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <!-- one joint -->
  <!-- from a to b -->
  <joint name="j1" type="continuous">
    <parent link="a"/>
    <child link="b"/>
    <axis xyz="0 0 0"/>
  </joint>
</robot>
