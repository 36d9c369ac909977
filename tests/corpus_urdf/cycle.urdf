<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="j1" type="continuous"><parent link="b"/><child link="c"/></joint>
  <joint name="j2" type="continuous"><parent link="c"/><child link="b"/></joint>
</robot>
