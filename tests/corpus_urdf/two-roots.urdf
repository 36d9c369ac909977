<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <link name="d"/>
  <joint name="j1" type="continuous"><parent link="a"/><child link="c"/></joint>
  <joint name="j2" type="continuous"><parent link="b"/><child link="d"/></joint>
</robot>
