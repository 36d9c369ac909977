<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <!-- one joint -->
  <!-- from a to b -->
  <joint name="j1" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <limit lower="-inf" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
