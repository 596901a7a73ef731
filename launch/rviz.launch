<!-- rviz with a saved config: rviz/dr_strategy.rviz (rooms and mazes: world markers, tf, camera,
     goal and landmark images, trajectory, landmarks and the current goal) or, for the kitchen,
     rviz/kitchen.rviz (the arm's and the kitchen's RobotModel, camera, goal and landmark images). -->
<launch>
  <arg name="world" default="" doc="the world shown: kitchen picks rviz/kitchen.rviz"/>
  <arg name="config" default="$(eval find('dr_strategy') + '/rviz/' + ('kitchen' if 'kitchen' in arg('world') else 'dr_strategy') + '.rviz')"/>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(arg config)" output="log">
    <!-- rviz/stubs holds an empty media_export package (Debian ships none; rviz asks for it). -->
    <env name="ROS_PACKAGE_PATH" value="$(optenv ROS_PACKAGE_PATH):$(find dr_strategy)/rviz/stubs"/>
  </node>
</launch>
