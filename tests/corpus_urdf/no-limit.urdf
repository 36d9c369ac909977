<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <!-- one joint -->
  <!-- from a to b -->
  <joint name="j1" type="revolute">
    <parent link="a"/>
    <child link="b"/>
  </joint>
</robot>
