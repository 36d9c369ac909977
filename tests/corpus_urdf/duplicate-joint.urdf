<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <!-- two joints of one name -->
  <joint name="j1" type="continuous">
    <parent link="a"/><child link="b"/>
  </joint>
  <!-- again -->
  <joint name="j1" type="continuous">
    <parent link="b"/><child link="c"/>
  </joint>
</robot>
