<robot name="r">
  <link name="b"/>
  <link name="a"/>
  <link name="a"/>
</robot>
